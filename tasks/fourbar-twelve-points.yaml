# Approximate four-bar path synthesis: 12 points, more than the 9 of Alt's problem, so the
# four-bar is fitted by least squares (docs/task-files.md). The points are coupler points of
# the made-up crank-rocker
#   A = (0, 0), B = (3.28, 0), C = (2.25, 0.53), D = (2.32, 3.02), coupler point P = (1.2, 3.16)
# (|AC| = 2.31 crank, |AB| = 3.28, |BD| = 3.17, |CD| = 2.49; close to a change point, which
# makes its joints well determined by its coupler curve), at crank angles 0°, 30°, ..., 330°,
# each coordinate with Gaussian noise of σ = 1e-3. bench/approximate_synthesis.sh checks that
# the fit recovers the four-bar.
mechanism: fourbar
fit: least_squares
points:
  - [1.1996131682383784, 3.1599606000432461]
  - [2.9986954585242116, 4.0920541693459231]
  - [2.6481535500834372, 4.2352196997911875]
  - [1.7263727498876145, 3.9647464749465815]
  - [0.81208907054032609, 3.1922518052451618]
  - [0.23446156890803038, 2.0891542520979081]
  - [-0.12429112151737363, 1.3388039579584712]
  - [-0.5842912753853402, 1.0255560875982233]
  - [-0.91989729498307315, 0.60685690830317651]
  - [-1.0071361672922119, 0.12688175252084161]
  - [-0.84799699427318598, -0.23001583568785314]
  - [-0.54043997201467486, -0.0038420151349737928]

# A second instance of Alt's nine-point problem (the shape of alt-nine-points.yaml), for the
# warm-start benchmark bench/warm_start_alt.sh: nine points on the coupler curve of another
# made-up crank-rocker, A = (-3, 1), B = (36, -2), C = A + 11·(cos 1.6, sin 1.6)
# = (-3.3212, 11.9953), D = (31, 27), coupler point P = (9, 41) at the first point; crank
# AC = 11, rocker BD = 29.43, coupler CD = 37.46, ground AB = 39.12 (Grashof: the crank turns
# fully). The points are its coupler point at crank rotations 0, 0.7, ..., 5.6 rad from the
# first configuration. All 8652 solutions are regular here (1442 classes).
mechanism: fourbar
units: mm
points:
  - [9, 41]
  - [1.5255957760540184, 38.401243649425538]
  - [-5.1413787493305048, 32.826846899054019]
  - [-9.1058355415453001, 26.51976039296094]
  - [-9.4254388228577373, 21.898174398350413]
  - [-5.6403444945754417, 21.587287155501507]
  - [2.3526380391373323, 27.095604355888977]
  - [11.401962409848791, 34.666351398392059]
  - [13.665258449412288, 39.623745699154583]

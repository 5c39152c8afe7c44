# A second instance of Alt's nine-point problem (same shape as alt-nine-points.yaml, for the
# warm-start benchmark bench/warm_start_alt.sh): nine points on the coupler curve of another
# made-up crank-rocker, A = (2, -3), B = (37, 4), C = A + 9·(cos 2.2, sin 2.2)
# = (-3.2965, 4.2765), D = (33, 30), coupler point P = (12, 44) at the first point; crank
# AC = 9, rocker BD = 26.31, coupler CD = 44.49, ground AB = 35.69 (Grashof). The points are
# its coupler point at crank rotations 0, 0.65, ..., 5.2 rad from the first configuration.
mechanism: fourbar
units: mm
points:
  - [12, 44]
  - [5.0890182073999846, 40.512100733945445]
  - [0.13796188204479165, 35.900399055461619]
  - [-1.9968056159528818, 31.945504322633393]
  - [-0.75870783077537052, 30.453461439700249]
  - [4.62744482746435, 32.768184657137951]
  - [14.336412230157892, 37.784388069301748]
  - [22.547961658619883, 41.737243563911811]
  - [22.551884683698241, 44.282984594862683]

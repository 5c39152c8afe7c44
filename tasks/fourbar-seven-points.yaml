# Four-bar path generation through 7 points with ground pivot A given (486 solutions in
# 243 cognate pairs). Points from the crank-rocker of alt-nine-points.yaml.
mechanism: fourbar
units: mm
fixed_pivots:
  A: [0, 0]
points:
  - [6.9799913883970275, 40.001169991102081]
  - [-0.2231317781169011, 42.202754060038501]
  - [-9.9696874615554307, 37.347259299557017]
  - [-17.430263973234275, 27.596377543111188]
  - [-20.325545850646073, 16.461943470883327]
  - [-18.077649916800954, 7.8707756266735753]
  - [-11.877868654678965, 6.3466406683021965]

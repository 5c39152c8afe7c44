# Alt's nine-point problem: nine points on the coupler curve of a crank-rocker with
# A = (0, 0), B = (40, 0), C = (8.1045, 12.6221), D = (38.8308, 34.9805) at the first point.
# synth fourbar finds all 4326 four-bars through them (1442 cognate triples), this one and
# its two Roberts cognates among the real ones.
mechanism: fourbar
units: mm
points:
  - [6.9799913883970275, 40.001169991102081]
  - [1.82144149152213, 42.357336722838383]
  - [-5.6988120935918918, 40.286183145680752]
  - [-12.867358192422691, 34.480330327820134]
  - [-18.000552395117506, 26.358971242394595]
  - [-20.260637088098587, 17.649504769283141]
  - [-19.364639385923638, 10.186294657542877]
  - [-15.677268599173081, 6.0308523287774101]
  - [-10.181583084037275, 7.4535355194606137]

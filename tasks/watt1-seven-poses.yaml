# Seven task poses of the Watt I six-bar of watt1-six-poses.yaml, with pivot A given (the
# crank's pivot). Solutions come in cognate pairs; runs estimate about 17,400 pairs (about
# 35,000 solutions; docs/watt1-runs.md). The 198,614 of the literature is the problem with the
# rocker's pivot B given: tasks/watt1-seven-poses-b.yaml.
# The crank A-C turns by 0.45 rad from pose to pose.
mechanism: watt1
units: mm
angles: deg
poses:
  - {x: 15, y: -7, theta: 23}
  - {x: 23.036700310768794, y: -7.3276556696905715, theta: 36.899913717802995}
  - {x: 27.776319829126091, y: -7.3000852692557849, theta: 48.104682164989555}
  - {x: 28.180038280837366, y: -8.7253864500360407, theta: 53.645842453603144}
  - {x: 26.020060043763912, y: -11.848280712142703, theta: 54.70793916274031}
  - {x: 24.04603221997921, y: -14.993184729137262, theta: 55.011785194538284}
  - {x: 23.559452642732587, y: -16.850749681954198, theta: 56.700944831804286}
fixed_pivots:
  A: [0, 0]

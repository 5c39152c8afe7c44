# Cyclic-5 with generic coefficients: every coefficient is a parameter, so synth builds a
# random start pair itself and finds all 70 solutions (the mixed volume) by monodromy.
#   build/synth solve tasks/cyclic5.yaml
variables: [z0, z1, z2, z3, z4]
parameters: [c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, c12, c13, c14, c15, c16, c17, c18, c19, c20, c21]
equations:
  - c0*z0 + c1*z1 + c2*z2 + c3*z3 + c4*z4
  - c5*z0*z1 + c6*z1*z2 + c7*z2*z3 + c8*z3*z4 + c9*z4*z0
  - c10*z0*z1*z2 + c11*z1*z2*z3 + c12*z2*z3*z4 + c13*z3*z4*z0 + c14*z4*z0*z1
  - c15*z0*z1*z2*z3 + c16*z1*z2*z3*z4 + c17*z2*z3*z4*z0 + c18*z3*z4*z0*z1 + c19*z4*z0*z1*z2
  - c20*z0*z1*z2*z3*z4 + c21

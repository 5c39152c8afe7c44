# A small example for `synth track` and `synth solve`: two equations, two unknowns, two
# parameters. Both commands read the same file.
variables: [x, y]
parameters: [a, b]
equations:
  - x^2 + a*y - 1
  - y^2 - b*x + 2*I      # I is the imaginary unit
start_parameters: {a: [-3, 3.5], b: [0.808, 1.556]}
target_parameters: {a: 1, b: [0, 1]}
start_solutions:
  - {x: [1.0, 0.5], y: [-0.2, 0.1]}

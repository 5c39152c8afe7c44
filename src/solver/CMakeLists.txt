synth_add_library(NAME solver
  SRCS expression.cc system.cc program.cc evaluator.cc
  DEPS synth_core Threads::Threads)
synth_add_test(NAME solver_test
  SRCS expression_test.cc evaluator_test.cc
  DEPS synth_solver)

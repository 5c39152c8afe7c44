synth_add_library(NAME solver
  SRCS expression.cc system.cc program.cc evaluator.cc block_solver.cc tracker.cc test_systems.cc solution_set.cc start_pair.cc monodromy.cc graph_search.cc trace_certificate.cc certify.cc interval_matrix.cc irreducibility.cc
       parameter_homotopy.cc endgame.cc
  DEPS synth_core Threads::Threads synth_qd)
synth_add_test(NAME solver_test
  SRCS expression_test.cc evaluator_test.cc block_solver_test.cc tracker_test.cc monodromy_test.cc graph_search_test.cc certify_test.cc trace_certificate_test.cc irreducibility_test.cc
       parameter_homotopy_test.cc endgame_test.cc
  DEPS synth_solver)
# errno is never read; without it the square roots of the block solver vectorize.
set_source_files_properties(block_solver.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
# The error-free transformations of libqd (ball.h) are exact only without fused multiply-adds, and
# the summation bounds of interval_matrix.cc are stated for separately rounded operations.
set_source_files_properties(certify.cc interval_matrix.cc certify_test.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

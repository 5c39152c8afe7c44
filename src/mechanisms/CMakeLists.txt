synth_add_library(NAME mechanisms SRCS fourbar.cc watt1.cc DEPS synth_solver)
synth_add_test(NAME mechanisms_test SRCS fourbar_test.cc watt1_test.cc
  DEPS synth_mechanisms synth_estimate)
synth_add_test(NAME watt1_block_test SRCS watt1_block_test.cc DEPS synth_mechanisms)

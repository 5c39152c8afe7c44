synth_add_library(NAME mechanisms SRCS fourbar.cc DEPS synth_solver)
synth_add_test(NAME mechanisms_test SRCS fourbar_test.cc DEPS synth_mechanisms)

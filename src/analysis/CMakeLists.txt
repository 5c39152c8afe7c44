synth_add_library(NAME analysis SRCS linkage_analysis.cc motion.cc DEPS synth_mechanisms)
synth_add_test(NAME linkage_analysis_test SRCS linkage_analysis_test.cc motion_test.cc
  DEPS synth_analysis)

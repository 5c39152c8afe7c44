find_package(Ceres REQUIRED)
synth_add_library(NAME refine SRCS refine.cc DEPS synth_mechanisms Ceres::ceres)
synth_add_test(NAME refine_test SRCS refine_test.cc DEPS synth_refine)

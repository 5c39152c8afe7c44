synth_add_library(NAME estimate SRCS capture_recapture.cc calibration.cc DEPS synth_core)
synth_add_test(NAME estimate_test SRCS capture_recapture_test.cc calibration_test.cc DEPS synth_estimate)

# Empirical coverage of the capture–recapture intervals (docs/estimator-calibration.md).
# Included from bench/CMakeLists.txt.
add_executable(estimator_calibration ${CMAKE_CURRENT_LIST_DIR}/estimator_calibration.cc)
target_link_libraries(estimator_calibration PRIVATE synth_estimate)
target_compile_options(estimator_calibration PRIVATE -Wall -Wextra -Wpedantic)

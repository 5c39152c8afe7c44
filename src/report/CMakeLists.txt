synth_add_library(NAME report
  SRCS run_directory.cc candidate_drawing.cc report.cc report_page.cc report_text.cc
  DEPS synth_analysis synth_io yaml-cpp nlohmann_json::nlohmann_json)
synth_add_test(NAME report_test SRCS report_test.cc DEPS synth_report)

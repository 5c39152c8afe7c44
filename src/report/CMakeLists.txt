synth_add_library(NAME report
  SRCS run_directory.cc candidate_drawing.cc report.cc report_page.cc report_text.cc
  DEPS synth_analysis synth_io yaml-cpp nlohmann_json::nlohmann_json)

synth_add_library(NAME io
  SRCS csv.cc candidate_filter.cc file_util.cc system_file.cc svg_plot.cc run_files.cc checkpoint.cc task_file.cc
       linkage_svg.cc solution_cache.cc
  DEPS synth_solver synth_estimate yaml-cpp nlohmann_json::nlohmann_json)

if(SYNTH_BUILD_TESTS)
  find_package(tinyxml2 REQUIRED)
  synth_add_test(NAME io_test
    SRCS csv_test.cc candidate_filter_test.cc file_util_test.cc system_file_test.cc svg_plot_test.cc task_file_test.cc checkpoint_test.cc
         linkage_svg_test.cc solution_cache_test.cc
    DEPS synth_io tinyxml2::tinyxml2)
endif()

# `synth export` (a library of its own: it needs the motion sampling of synth_analysis).
synth_add_library(NAME export SRCS linkage_export.cc linkage_export_format.cc
  DEPS synth_io synth_analysis)
if(SYNTH_BUILD_TESTS)
  synth_add_test(NAME linkage_export_test SRCS linkage_export_test.cc DEPS synth_export)
endif()

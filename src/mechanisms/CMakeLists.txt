synth_add_library(NAME mechanisms SRCS fourbar.cc watt1.cc DEPS synth_solver)
synth_add_test(NAME mechanisms_test SRCS fourbar_test.cc watt1_test.cc
  DEPS synth_mechanisms synth_estimate)
synth_add_test(NAME watt1_block_test SRCS watt1_block_test.cc DEPS synth_mechanisms)
# The mechanisms synth designs (mechanism.h): each one's task, family and candidate pipeline.
synth_add_library(NAME mechanism_catalog
  SRCS registry.cc ranking.cc fourbar_columns.cc fourbar_mechanism.cc watt1_mechanism.cc burmester.cc
  DEPS synth_mechanisms synth_refine synth_analysis synth_io synth_report synth_export)
synth_add_test(NAME mechanism_catalog_test SRCS mechanism_catalog_test.cc
  DEPS synth_mechanism_catalog)
if(TARGET mechanism_catalog_test)
  target_compile_definitions(mechanism_catalog_test PRIVATE SYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
synth_add_test(NAME burmester_test SRCS burmester_test.cc DEPS synth_mechanism_catalog)
if(TARGET burmester_test)
  target_compile_definitions(burmester_test PRIVATE SYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

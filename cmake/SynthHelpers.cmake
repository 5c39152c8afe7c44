# synth_add_library(NAME name SRCS ... DEPS ...)
# One static library per module folder, named synth_<name>, with the repository root as
# include directory so that headers are included as "src/<module>/<file>.h".
function(synth_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS" ${ARGN})
  add_library(synth_${ARG_NAME} STATIC ${ARG_SRCS})
  target_include_directories(synth_${ARG_NAME} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(synth_${ARG_NAME} PUBLIC ${ARG_DEPS})
  target_compile_options(synth_${ARG_NAME} PRIVATE -Wall -Wextra -Wpedantic -Wno-restrict)
  # Position-independent so that the Python module (python/) can link the libraries into a
  # shared object; without semantic interposition GCC still inlines across functions as in -fPIE.
  set_target_properties(synth_${ARG_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(synth_${ARG_NAME} PRIVATE -fno-semantic-interposition)
endfunction()

# synth_add_test(NAME name SRCS ... DEPS ... [LABELS ...])
# A GoogleTest executable registered with CTest, one CTest entry per TEST().
function(synth_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS;LABELS" ${ARGN})
  if(NOT SYNTH_BUILD_TESTS)
    return()
  endif()
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_options(${ARG_NAME} PRIVATE -Wall -Wextra -Wno-restrict -Wno-mismatched-new-delete)
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

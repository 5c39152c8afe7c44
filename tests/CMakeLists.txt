# Integration tests: run the synth executable as a user would.
synth_add_test(NAME cli_test SRCS cli_test.cc DEPS synth_io synth_solver LABELS integration)
if(TARGET cli_test)
  target_compile_definitions(cli_test PRIVATE SYNTH_BINARY="$<TARGET_FILE:synth>")
  add_dependencies(cli_test synth)
endif()

synth_add_test(NAME fourbar_cli_test SRCS fourbar_cli_test.cc DEPS synth_io LABELS integration)
if(TARGET fourbar_cli_test)
  target_compile_definitions(fourbar_cli_test PRIVATE SYNTH_BINARY="$<TARGET_FILE:synth>"
                                                      SYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(fourbar_cli_test synth)
endif()

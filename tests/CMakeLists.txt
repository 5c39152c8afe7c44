# Integration tests: run the synth executable as a user would.
synth_add_test(NAME cli_test SRCS cli_test.cc DEPS synth_io synth_solver LABELS integration)
if(TARGET cli_test)
  target_compile_definitions(cli_test PRIVATE SYNTH_BINARY="$<TARGET_FILE:synth>")
  add_dependencies(cli_test synth)
endif()

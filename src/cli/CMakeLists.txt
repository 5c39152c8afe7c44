synth_add_library(NAME cli_commands
  SRCS run_support.cc monodromy_run.cc track_command.cc solve_command.cc target_run.cc
       estimate_command.cc
       mechanism_command.cc mechanism_run.cc certify_command.cc draw_command.cc rank_command.cc
       export_command.cc report_command.cc
       certificate_scope.cc help_format.cc progress.cc app.cc
  DEPS synth_io synth_estimate synth_solver synth_parallel synth_mechanism_catalog synth_export
       synth_report)
if(CLI11_FOUND)
  target_link_libraries(synth_cli_commands PUBLIC CLI11::CLI11)
else()
  target_include_directories(synth_cli_commands PUBLIC ${CLI11_INCLUDE_DIR})
endif()

add_executable(synth main.cc)
target_link_libraries(synth PRIVATE synth_cli_commands)
set_source_files_properties(app.cc PROPERTIES COMPILE_DEFINITIONS SYNTH_VERSION="${PROJECT_VERSION}")
# The executable lives at build/synth.
set_target_properties(synth PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

synth_add_test(NAME cli_commands_test SRCS certificate_scope_test.cc help_format_test.cc
               certification_exit_test.cc progress_test.cc DEPS synth_cli_commands)

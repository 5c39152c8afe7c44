# Integration tests: run the synth executable as a user would. Each knows the executable
# (SYNTH_BINARY) and the source tree (SYNTH_SOURCE_DIR, for the shipped tasks), and is built
# after synth.
function(synth_add_cli_test name)
  synth_add_test(NAME ${name} SRCS ${name}.cc DEPS synth_io ${ARGN} LABELS integration)
  if(TARGET ${name})
    target_compile_definitions(${name} PRIVATE SYNTH_BINARY="$<TARGET_FILE:synth>"
                                               SYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${name} synth)
  endif()
endfunction()

find_package(tinyxml2 REQUIRED)
synth_add_cli_test(cli_test synth_solver)
synth_add_cli_test(fourbar_cli_test synth_mechanisms)
synth_add_cli_test(watt1_cli_test)
synth_add_cli_test(burmester_cli_test)
synth_add_cli_test(draw_cli_test synth_mechanisms tinyxml2::tinyxml2)
# Opens report.html in headless Chromium (skipped when /usr/bin/chromium is absent).
synth_add_cli_test(report_cli_test)
synth_add_cli_test(warm_start_cli_test synth_mechanisms)
synth_add_cli_test(soundness_cli_test synth_solver)
synth_add_cli_test(target_cli_test)
synth_add_cli_test(rank_cli_test)
synth_add_cli_test(interrupt_cli_test)
# The bench/systems/ families solved to their published instances (seconds on 2 cores).
synth_add_cli_test(benchmark_families_test)
synth_add_cli_test(hostile_input_cli_test synth_solver)
synth_add_cli_test(command_line_cli_test synth_export)

synth_add_cli_test(mpi_cli_test)
if(TARGET mpi_cli_test)
  set(SYNTH_TEST_MPIEXEC "")
  if(SYNTH_HAVE_MPI AND MPIEXEC_EXECUTABLE)
    set(SYNTH_TEST_MPIEXEC "${MPIEXEC_EXECUTABLE}")
    target_compile_definitions(mpi_cli_test PRIVATE SYNTH_HAVE_MPI=1)
  endif()
  target_compile_definitions(mpi_cli_test PRIVATE SYNTH_MPIEXEC="${SYNTH_TEST_MPIEXEC}")
endif()

# Seeded mutation fuzzing of every input format (label fuzz; SYNTH_FUZZ_SECONDS per format).
synth_add_test(NAME input_fuzz_test SRCS input_fuzz_test.cc DEPS synth_io LABELS fuzz)
if(TARGET input_fuzz_test)
  target_compile_definitions(input_fuzz_test PRIVATE SYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# synth export's DXF read back by a DXF library (python3-ezdxf; skipped where it is missing).
find_program(SYNTH_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SYNTH_PYTHON3)
  add_test(NAME export_dxf_test
           COMMAND ${SYNTH_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/export_dxf_test.py
                   $<TARGET_FILE:synth> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/export_dxf)
  set_tests_properties(export_dxf_test PROPERTIES LABELS integration SKIP_RETURN_CODE 77
                       TIMEOUT 120)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/export_dxf)
endif()

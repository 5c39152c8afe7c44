# The Python module: build/python/synth/ holds the package (python/synth/*.py, copied at build
# time) and its compiled half _synth, so that PYTHONPATH=build/python python3 -c 'import synth'
# works. `cmake --install build` makes it importable without PYTHONPATH (install_path.py).
find_package(Python 3 COMPONENTS Interpreter Development.Module)
if(NOT Python_FOUND)
  message(STATUS "Python headers not found: no Python module (apt install python3-dev)")
  return()
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: no Python module (apt install pybind11-dev)")
  return()
endif()

set(SYNTH_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(synth_python MODULE synth_module.cc)
target_link_libraries(synth_python PRIVATE synth_cli_commands)
set_target_properties(synth_python PROPERTIES OUTPUT_NAME _synth
                                              LIBRARY_OUTPUT_DIRECTORY ${SYNTH_PYTHON_DIR}/synth)

set(package_sources synth/__init__.py)
set(package_copies)
foreach(source ${package_sources})
  set(copy ${SYNTH_PYTHON_DIR}/${source})
  add_custom_command(OUTPUT ${copy}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${source} ${copy}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  list(APPEND package_copies ${copy})
endforeach()
add_custom_target(synth_python_package ALL DEPENDS ${package_copies})
add_dependencies(synth_python synth_python_package)

# A .pth file in the interpreter's site directory (the user's, or the system's for a venv)
# that puts build/python on sys.path: a rebuild is then seen without installing again.
install(CODE "execute_process(COMMAND \"${Python_EXECUTABLE}\"
                \"${CMAKE_CURRENT_SOURCE_DIR}/install_path.py\" \"${SYNTH_PYTHON_DIR}\"
                COMMAND_ERROR_IS_FATAL ANY)")

if(SYNTH_BUILD_TESTS)
  add_test(NAME python_module_test
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_synth.py -v
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(python_module_test PROPERTIES
    LABELS integration
    ENVIRONMENT "PYTHONPATH=${SYNTH_PYTHON_DIR};SYNTH_BINARY=$<TARGET_FILE:synth>;SYNTH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

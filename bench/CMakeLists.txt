add_executable(tracker_bench tracker_bench.cc)
target_link_libraries(tracker_bench PRIVATE synth_solver synth_mechanisms)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/estimator_calibration.cmake AND TARGET synth_estimate)
  include(${CMAKE_CURRENT_SOURCE_DIR}/estimator_calibration.cmake)
endif()

if(TARGET synth_mechanisms AND TARGET synth_io)
  add_executable(mechanism_monodromy mechanism_monodromy.cc)
  target_link_libraries(mechanism_monodromy PRIVATE synth_mechanism_catalog synth_estimate
                        synth_io synth_solver yaml-cpp)
  target_compile_definitions(mechanism_monodromy PRIVATE SYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(TARGET synth_mechanisms AND TARGET synth_io)
  add_executable(graph_monodromy graph_monodromy.cc)
  target_link_libraries(graph_monodromy PRIVATE synth_mechanism_catalog synth_io synth_solver
                        yaml-cpp)
  target_include_directories(graph_monodromy PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(graph_monodromy PRIVATE SYNTH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(TARGET synth_mechanisms AND TARGET synth_io)
  add_executable(solution_set_memory solution_set_memory.cc)
  target_link_libraries(solution_set_memory PRIVATE synth_io synth_mechanisms synth_solver)
endif()

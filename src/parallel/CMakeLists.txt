# Cluster runs over Open MPI. Without MPI the module still builds, and Cluster::Join says why
# it cannot run.
synth_add_library(NAME parallel SRCS cluster.cc DEPS synth_solver)
if(SYNTH_HAVE_MPI)
  target_link_libraries(synth_parallel PUBLIC MPI::MPI_CXX)
  target_compile_definitions(synth_parallel PRIVATE SYNTH_HAVE_MPI=1)
endif()

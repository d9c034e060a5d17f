# The `design` program under mpirun: registered only when the MPI backend is built and an
# mpirun was found (DESIGN_WITH_MPI=OFF or no OpenMPI: no test, nothing to skip).
if(DESIGN_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  design_test(mpi_run SOURCES mpi_run_test.cc DEPS nlohmann_json::nlohmann_json LABELS mpi)
  if(TARGET test_mpi_run)
    add_dependencies(test_mpi_run design_cli)
    target_compile_definitions(test_mpi_run PRIVATE DESIGN_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()

# The explicit executor (threads) and the distributed loop over a ProcessGroup. The MPI backend
# is optional: without it (DESIGN_WITH_MPI=OFF, or no MPI found) no_mpi.cc reports MPI
# unavailable and everything else builds and runs on threads alone.
option(DESIGN_WITH_MPI "Build the MPI backend of the sweep engine (OpenMPI: libopenmpi-dev)" ON)
set(DESIGN_HAVE_MPI OFF)
if(DESIGN_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(DESIGN_HAVE_MPI ON)
  else()
    message(STATUS "design: MPI not found; the sweep engine runs on threads only "
                   "(apt-get install libopenmpi-dev openmpi-bin for the MPI backend)")
  endif()
endif()
message(STATUS "design: MPI backend: ${DESIGN_HAVE_MPI}")
set(DESIGN_HAVE_MPI ${DESIGN_HAVE_MPI} CACHE INTERNAL "the MPI backend is built")

if(DESIGN_HAVE_MPI)
  set(mpi_source src/mpi_process_group.cc)
  set(mpi_deps MPI::MPI_CXX)
else()
  set(mpi_source src/no_mpi.cc)
  set(mpi_deps "")
endif()
design_library(parallel INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES src/executor.cc src/process_group.cc src/distributed_for.cc ${mpi_source}
  PUBLIC_DEPS Threads::Threads
  PRIVATE_DEPS ${mpi_deps})

# ranks/: the MPI ranks of a job (team.h). With MPI (QFLOW_MPI, on where an MPI is found) the
# calls go to MPI; without it there is one rank and they are local no-ops.
if(QFLOW_HAVE_MPI)
  add_library(qflow_ranks team.cpp mpi.cpp)
  target_link_libraries(qflow_ranks PUBLIC MPI::MPI_CXX)
else()
  add_library(qflow_ranks team.cpp serial.cpp)
endif()
target_include_directories(qflow_ranks PUBLIC ${PROJECT_SOURCE_DIR})

# Sweeps across machines (`mpirun -np P blockrun sweep`, docs/sweeps.md), over Open MPI. Only
# this library and the blockrun program link MPI; a plain `blockrun` or `blockrun sweep` never
# initialises it.
if(MPI_CXX_FOUND)
  blockrun_library(blockrun_mpi LINK blockrun_analysis MPI::MPI_CXX)
endif()

# Many runs of one diagram: sweeps (docs/sweeps.md).
blockrun_library(blockrun_analysis LINK blockrun_run)
add_subdirectory(mpi)

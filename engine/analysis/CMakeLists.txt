# Many runs of one diagram: sweeps (docs/sweeps.md); linearize and trim (docs/diagram-format.md#linearization-and-trim,
# SUNDIALS KINSOL for trim's Newton).
blockrun_library(blockrun_analysis LINK blockrun_run SUNDIALS::kinsol_shared)
add_subdirectory(mpi)

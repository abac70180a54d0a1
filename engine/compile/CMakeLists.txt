# Compiling: a Diagram to a Program, everything decided before the first step (flatten, resolve
# parameters, sample times, sizes, sort, rates, the arena, enabled groups).
blockrun_library(blockrun_compile LINK blockrun_load blockrun_solvers)

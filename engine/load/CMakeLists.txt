# Loading: JSON read with the line and column of every value, and a diagram file to a Diagram,
# checked key by key (docs/diagram-format.md#1-a-diagram-file).
blockrun_library(blockrun_load LINK blockrun_engine blockrun_solvers)

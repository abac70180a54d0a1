# Math (docs/diagram-format.md#42-math); Fcn evaluates expressions with the diagram's parameters.
blockrun_library(blockrun_blocks_math LINK blockrun_blocks_common blockrun_compile)

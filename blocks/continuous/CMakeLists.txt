# Continuous state (docs/diagram-format.md#47-continuous): Integrator, StateSpace, TransferFunction.
blockrun_library(blockrun_blocks_continuous LINK blockrun_blocks_common)

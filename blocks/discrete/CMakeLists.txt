# Discrete blocks (docs/diagram-format.md#43-discrete), with their continuous forms (PID, TransportDelay).
blockrun_library(blockrun_blocks_discrete LINK blockrun_blocks_common)

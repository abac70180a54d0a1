# Structure: Subsystem, Inport, Outport (the engine flattens them away).
blockrun_library(blockrun_blocks_structure LINK blockrun_engine)

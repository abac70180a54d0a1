# Lookup tables: Lookup1D, Lookup2D.
blockrun_library(blockrun_blocks_lookup LINK blockrun_blocks_common)

# What several families share: limits, linear systems, the regularity checks.
blockrun_library(blockrun_blocks_common LINK blockrun_engine)

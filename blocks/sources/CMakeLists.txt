# Sources (docs/diagram-format.md#41-sources): FromWorkspace reads CSV and MAT-files (io).
blockrun_library(blockrun_blocks_sources LINK blockrun_blocks_common blockrun_io)

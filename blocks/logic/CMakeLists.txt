# Logic: Switch, RelationalOperator, LogicalOperator.
blockrun_library(blockrun_blocks_logic LINK blockrun_blocks_common)

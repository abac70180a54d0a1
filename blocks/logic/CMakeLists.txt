# Logic: Switch, RelationalOperator, LogicalOperator, HitCrossing.
blockrun_library(blockrun_blocks_logic LINK blockrun_blocks_common)

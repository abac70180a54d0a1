# Sinks (docs/diagram-format.md#44-sinks): logs (run), pictures, the arm's animation (robotics).
blockrun_library(blockrun_blocks_sinks LINK blockrun_run blockrun_pictures blockrun_blocks_robotics blockrun_blocks_common)

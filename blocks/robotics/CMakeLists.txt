# Robotics (docs/diagram-format.md#45-robotics): thin blocks over the robot library (robot/).
blockrun_library(blockrun_blocks_robotics LINK blockrun_robot blockrun_blocks_common)

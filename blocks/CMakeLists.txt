# The block library: a folder per family, each a library with its registration
# (blocks/<family>/<family>.hpp), over the shared helpers (common/), the robot library
# (robotics/robot/) and the pictures (pictures/). This folder's own library is the standard
# registry that adds every family.
add_subdirectory(common)
add_subdirectory(robotics/robot)
add_subdirectory(pictures)
foreach(family sources math discrete continuous logic lookup structure robotics sinks)
  add_subdirectory(${family})
endforeach()
blockrun_library(blockrun_blocks LINK
  blockrun_blocks_sources blockrun_blocks_math blockrun_blocks_discrete blockrun_blocks_continuous
  blockrun_blocks_logic blockrun_blocks_lookup blockrun_blocks_structure blockrun_blocks_robotics
  blockrun_blocks_sinks)
# <blockrun.hpp>, the one header a program embedding blockrun includes (include/).
target_include_directories(blockrun_blocks PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

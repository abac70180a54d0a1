# The robot library: DH and URDF robots, kinematics, dynamics. It has no idea that blocks exist.
# URDF robots: urdfdom, the parser ROS uses, and tinyxml2 for the lines of the file.
blockrun_library(blockrun_robot LINK blockrun_load urdfdom::urdfdom_model tinyxml2::tinyxml2)
# kinematics.cpp alone takes a minute to compile: in a batch it would be the build's long pole.
set_target_properties(blockrun_robot PROPERTIES UNITY_BUILD OFF)

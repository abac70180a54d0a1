#include "blocks/robotics/robotics.hpp"
#include "blocks/robotics/direct_kinematics.hpp"
#include "blocks/robotics/jacobian_subsystem.hpp"
#include "blocks/robotics/manipulability.hpp"
#include "blocks/robotics/null_space_subsystem.hpp"
#include "blocks/robotics/pose_error.hpp"
#include "blocks/robotics/pose_from_vector.hpp"
#include "blocks/robotics/robot_cache.hpp"

namespace blockrun {

// The robotics family (docs/diagram-format.md#45-robotics), and the diagrams' "robots".
void add_robotics_blocks(Registry& registry) {
  registry.add<blocks::DirectKinematics>();
  registry.add<blocks::JacobianSubsystem>();
  registry.add<blocks::NullSpaceSubsystem>();
  registry.add<blocks::Manipulability>();
  registry.add<blocks::PoseError>();
  registry.add<blocks::PoseFromVector>();
  blocks::add_robot_definitions(registry);
}

}  // namespace blockrun

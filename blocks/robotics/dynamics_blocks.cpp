#include "blocks/robotics/robotics.hpp"
#include "blocks/robotics/forward_dynamics.hpp"
#include "blocks/robotics/inverse_dynamics.hpp"
#include "blocks/robotics/manipulator_dynamics.hpp"
#include "blocks/robotics/manipulator_energy.hpp"

namespace blockrun {

// The dynamics blocks of docs/diagram-format.md#45-robotics, and ManipulatorEnergy for logging; they need the robot's link
// inertias (docs/diagram-format.md#5-robots).
void add_dynamics_blocks(Registry& registry) {
  registry.add<blocks::ManipulatorDynamics>();
  registry.add<blocks::ForwardDynamics>();
  registry.add<blocks::InverseDynamics>();
  registry.add<blocks::ManipulatorEnergy>();
}

}  // namespace blockrun

#include "blocks/robotics/robotics.hpp"
#include "blocks/robotics/forward_dynamics.hpp"
#include "blocks/robotics/inverse_dynamics.hpp"
#include "blocks/robotics/manipulator_dynamics.hpp"
#include "blocks/robotics/manipulator_energy.hpp"

namespace blockrun {

// The dynamics blocks of spec 4.5, and ManipulatorEnergy for logging; they need the robot's link
// inertias (spec section 5).
void add_dynamics_blocks(Registry& registry) {
  registry.add<blocks::ManipulatorDynamics>();
  registry.add<blocks::ForwardDynamics>();
  registry.add<blocks::InverseDynamics>();
  registry.add<blocks::ManipulatorEnergy>();
}

}  // namespace blockrun

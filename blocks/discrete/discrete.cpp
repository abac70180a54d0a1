#include "blocks/discrete/delay.hpp"
#include "blocks/discrete/discrete_derivative.hpp"
#include "blocks/discrete/discrete_integrator.hpp"
#include "blocks/discrete/discrete_state_space.hpp"
#include "blocks/discrete/discrete_transfer_function.hpp"
#include "blocks/discrete/pid.hpp"
#include "blocks/discrete/transport_delay.hpp"
#include "blocks/discrete/unit_delay.hpp"
#include "blocks/discrete/zero_order_hold.hpp"
#include "blocks/discrete/discrete.hpp"

namespace blockrun {

void add_discrete_blocks(Registry& registry) {
  registry.add<blocks::DiscreteIntegrator>();
  registry.add<blocks::UnitDelay>();
  registry.add<blocks::DiscreteDerivative>();
  registry.add<blocks::DiscreteStateSpace>();
  registry.add<blocks::DiscreteTransferFunction>();
  registry.add<blocks::ZeroOrderHold>();
  // docs/diagram-format.md#48-simulinks-common-blocks.
  registry.add<blocks::Delay>();
  registry.add<blocks::TransportDelay>();
  registry.add<blocks::PID>();
}

}  // namespace blockrun

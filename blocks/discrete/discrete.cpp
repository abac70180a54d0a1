#include "blocks/discrete/discrete_derivative.hpp"
#include "blocks/discrete/discrete_integrator.hpp"
#include "blocks/discrete/unit_delay.hpp"
#include "blocks/library.hpp"

namespace blockrun {

void add_discrete_blocks(Registry& registry) {
  registry.add<blocks::DiscreteIntegrator>();
  registry.add<blocks::UnitDelay>();
  registry.add<blocks::DiscreteDerivative>();
}

}  // namespace blockrun

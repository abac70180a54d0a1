#include "blocks/continuous/integrator.hpp"
#include "blocks/continuous/state_space.hpp"
#include "blocks/continuous/continuous.hpp"

namespace blockrun {

void add_continuous_blocks(Registry& registry) {
  registry.add<blocks::Integrator>();
  registry.add<blocks::StateSpace>();
  registry.add(blocks::TransferFunction::info());
}

}  // namespace blockrun

#include "blocks/sources/sources.hpp"
#include "blocks/sources/clock.hpp"
#include "blocks/sources/constant.hpp"
#include "blocks/sources/cubic_trajectory.hpp"
#include "blocks/sources/from_workspace.hpp"
#include "blocks/sources/ground.hpp"
#include "blocks/sources/pulse_generator.hpp"
#include "blocks/sources/ramp.hpp"
#include "blocks/sources/random_number.hpp"
#include "blocks/sources/signal_generator.hpp"
#include "blocks/sources/sine.hpp"
#include "blocks/sources/step.hpp"
#include "blocks/sources/uniform_random_number.hpp"

namespace blockrun {

void add_source_blocks(Registry& registry) {
  registry.add<blocks::Constant>();
  registry.add<blocks::Clock>();
  registry.add<blocks::FromWorkspace>();
  registry.add<blocks::CubicTrajectory>();
  registry.add<blocks::StepBlock>();
  registry.add<blocks::Sine>();
  registry.add<blocks::Ramp>();
  registry.add<blocks::RandomNumber>();
  registry.add<blocks::UniformRandomNumber>();
  // docs/diagram-format.md#48-simulinks-common-blocks.
  registry.add<blocks::Ground>();
  registry.add<blocks::PulseGenerator>();
  registry.add<blocks::SignalGenerator>();
}

}  // namespace blockrun

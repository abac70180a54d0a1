#include "blocks/lookup/lookup.hpp"
#include "blocks/lookup/lookup_1d.hpp"
#include "blocks/lookup/lookup_2d.hpp"

namespace blockrun {

// The lookup-table family (docs/diagram-format.md#48-simulinks-common-blocks).
void add_lookup_blocks(Registry& registry) {
  registry.add<blocks::Lookup1D>();
  registry.add<blocks::Lookup2D>();
}

}  // namespace blockrun

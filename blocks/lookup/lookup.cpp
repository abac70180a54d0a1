#include "blocks/lookup/lookup.hpp"
#include "blocks/lookup/lookup_1d.hpp"
#include "blocks/lookup/lookup_2d.hpp"

namespace blockrun {

// The lookup-table family (spec 4.8).
void add_lookup_blocks(Registry& registry) {
  registry.add<blocks::Lookup1D>();
  registry.add<blocks::Lookup2D>();
}

}  // namespace blockrun

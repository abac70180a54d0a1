// Helpers shared by the block tests: the registry and refusals (col, scalar and the constants
// are in tests/support.hpp).
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "blocks/library.hpp"
#include "engine/testing.hpp"
#include "tests/support.hpp"

namespace blockrun::test {

inline const Registry& registry() {
  static const Registry r = standard_registry();
  return r;
}

// The Error a block's construction or size inference throws (a failure if there is none).
inline Error refusal(const std::string& type, const Json& params, std::vector<Size> sizes,
                     const HarnessOptions& options = {}) {
  try {
    BlockHarness h(registry(), type, params, std::move(sizes), options);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << type << " " << params.dump() << ": not refused";
  return Error("(not refused)");
}

// The whole message (what, where, hint) as the user sees it.
inline std::string text(const Error& e) { return e.what(); }

}  // namespace blockrun::test

// Helpers shared by the block tests: the registry and refusals (col, scalar and the constants
// are in tests/support/support.hpp).
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <map>
#include <string>
#include <vector>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/support/support.hpp"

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

// A size context whose input is not known yet: a block in a feedback loop, asked before its
// source. It records the output sizes the block sets anyway.
class InputNotReady final : public SizeContext {
 public:
  Size input(int) const override { throw SizeNotReady{}; }
  bool input_known(int) const override { return false; }
  void set_output(int i, Size s) override { set[i] = s; }
  std::string source_of(int) const override { return "'loop.out'"; }
  Error input_error(int, const std::string& m, const std::string& h) const override { return Error(m, {}, h); }
  Error error(const std::string& m, const std::string& h) const override { return Error(m, {}, h); }
  std::map<int, Size> set;
};

// The whole message (what, where, hint) as the user sees it.
inline std::string text(const Error& e) { return e.what(); }

}  // namespace blockrun::test

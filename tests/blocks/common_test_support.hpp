// Helpers shared by the tests of spec 4.8's blocks: the registry, column vectors, refusals.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "blocks/library.hpp"
#include "engine/testing.hpp"

namespace blockrun::test {

inline const Registry& registry() {
  static const Registry r = standard_registry();
  return r;
}

inline Eigen::MatrixXd col(std::initializer_list<double> values) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index i = 0;
  for (double v : values) m(i++, 0) = v;
  return m;
}

inline Eigen::MatrixXd scalar(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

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

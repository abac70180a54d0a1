// Shared helpers for the engine tests: compile a diagram written inline, run it, read logs.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "blockrun.hpp"
#include "tests/support/support.hpp"

namespace blockrun::testing {

namespace fs = std::filesystem;

using blockrun::test::TempDir;

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The standard library, plus whatever a test adds.
inline Registry& test_registry() {
  static Registry registry = standard_registry();
  return registry;
}

inline Program compile_text(const std::string& json, const CompileOptions& options = {},
                            const std::string& file = "test.json", const Registry& registry = test_registry()) {
  auto model = load_diagram_text(json, file, registry);
  return compile(*model, registry, options);
}

// The paths of the program's blocks, in execution order.
inline std::vector<std::string> order_of(const Program& p) {
  std::vector<std::string> out;
  for (const auto& b : p.blocks()) out.push_back(b.path);
  return out;
}

inline std::size_t index_of(const Program& p, const std::string& path) {
  const auto order = order_of(p);
  return static_cast<std::size_t>(std::find(order.begin(), order.end(), path) - order.begin());
}

// The message of the Error that `f` throws ("" if it throws none).
template <class F>
Error expect_error(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "expected a blockrun::Error";
  return Error("no error");
}

// A diagram text from its parts.
inline std::string diagram(const std::string& blocks, const std::string& links, const std::string& simulation = R"({"dt": 0.1, "t_final": 1})",
                           const std::string& extra = "") {
  return R"({"blockrun": 1, "name": "t", "simulation": )" + simulation + (extra.empty() ? "" : ", " + extra) +
         R"(, "blocks": [)" + blocks + R"(], "links": [)" + links + "]}";
}

}  // namespace blockrun::testing

// Runs robotics blocks through the engine: a one-step diagram with Constant inputs, the block
// under test and a ToWorkspace on each output read back as matrices, so that the blocks are also
// checked wired into a compiled diagram. (BlockHarness takes robots too, through
// HarnessOptions::robots: tests/blocks/robotics/harness_robots_test.cpp.)
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "blocks/library.hpp"
#include "blocks/robotics/robot/robot.hpp"
#include "engine/error.hpp"
#include "engine/load/diagram.hpp"
#include "engine/compile/program.hpp"
#include "engine/run/simulator.hpp"

namespace robotics_test {

using blockrun::Json;

inline std::string robot_file(const std::string& name) {
  std::string path = BLOCKRUN_SOURCE_DIR;  // appended piece by piece: GCC 12 warns falsely on a + chain here
  path += "/diagrams/robots/";
  path += name;
  path += ".json";
  return path;
}

inline blockrun::robot::Robot load_robot(const std::string& name) {
  return blockrun::robot::robot_from_file(robot_file(name), name);
}

inline Json matrix_json(const Eigen::MatrixXd& m) {
  if (m.cols() == 1) {
    Json a = Json::array();
    for (Eigen::Index i = 0; i < m.rows(); ++i) a.push_back(m(i, 0));
    return a;
  }
  Json rows = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    Json row = Json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

struct Input {
  std::string port;
  Eigen::MatrixXd value;
};

// The diagram: robots {robot: file}, Constants c_<port> into `dut`, ToWorkspace log_<port> on
// every listed output.
inline Json one_block_diagram(const std::string& type, const Json& params, const std::vector<Input>& inputs,
                              const std::vector<std::string>& outputs) {
  Json d = {{"blockrun", 1}, {"name", "one_block"}, {"simulation", {{"dt", 0.001}, {"t_final", 0}}}};
  d["robots"] = Json::object();
  for (const char* r : {"scara", "planar3", "arm4"}) d["robots"][r] = robot_file(r);
  // URDF robots (docs/diagram-format.md#51-urdf-robots): the 4R arm as URDF, and the UR5.
  for (const char* r : {"arm4", "ur5"})
    d["robots"][std::string(r) + "_urdf"] = std::string(BLOCKRUN_SOURCE_DIR) + "/diagrams/robots/" + r + ".urdf";
  Json blocks = Json::array(), links = Json::array();
  blocks.push_back({{"name", "dut"}, {"type", type}, {"params", params}});
  for (const Input& in : inputs) {
    blocks.push_back({{"name", "c_" + in.port}, {"type", "Constant"}, {"params", {{"value", matrix_json(in.value)}}}});
    links.push_back({{"from", "c_" + in.port}, {"to", "dut." + in.port}});
  }
  for (const std::string& out : outputs) {
    blocks.push_back({{"name", "log_" + out}, {"type", "ToWorkspace"}});
    links.push_back({{"from", "dut." + out}, {"to", "log_" + out}});
  }
  d["blocks"] = blocks;
  d["links"] = links;
  return d;
}

inline blockrun::Program compile_text(const Json& diagram) {
  static const blockrun::Registry registry = blockrun::standard_registry();
  const auto model = blockrun::load_diagram_text(diagram.dump(2), std::string(BLOCKRUN_SOURCE_DIR) + "/test.json", registry);
  return blockrun::compile(*model, registry);
}

struct Outputs {
  std::vector<Eigen::MatrixXd> values;  // one per requested output, shaped rows x cols
  std::vector<double> arena;            // every signal's values after the step
};

// Runs the one-block diagram for one step and returns the requested outputs, reshaped.
inline Outputs run_block(const std::string& type, const Json& params, const std::vector<Input>& inputs,
                         const std::vector<std::pair<std::string, blockrun::Size>>& outputs) {
  std::vector<std::string> names;
  for (const auto& [name, size] : outputs) names.push_back(name);
  blockrun::Simulator sim(compile_text(one_block_diagram(type, params, inputs, names)));
  const blockrun::RunResult result = sim.run();
  if (result.failure) throw *result.failure;
  Outputs o;
  for (const auto& [name, size] : outputs) {
    const Eigen::MatrixXd log = sim.log("log_" + name);
    Eigen::MatrixXd v(size.rows, size.cols);
    for (int r = 0; r < size.rows; ++r)
      for (int c = 0; c < size.cols; ++c) v(r, c) = log(0, 1 + r * size.cols + c);  // row by row
    o.values.push_back(v);
  }
  o.arena = const_cast<blockrun::Program&>(sim.program()).arena();
  return o;
}

// The Error a compile of this diagram throws (fails the test if none is thrown).
inline blockrun::Error compile_error(const Json& diagram) {
  try {
    compile_text(diagram);
  } catch (const blockrun::Error& e) {
    return e;
  }
  ADD_FAILURE() << "the diagram compiled";
  return blockrun::Error("no error");
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace robotics_test

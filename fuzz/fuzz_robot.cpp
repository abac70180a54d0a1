// libFuzzer target: a robot file's text, read as the diagram loader reads one (the JSON reader,
// then robot_from_json), then its kinematics and dynamics at q = 0 and at q = 1. A refusal
// (blockrun::Error) is fine; any other exception, a crash or undefined behaviour is a bug.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>

#include "blocks/robotics/robot/dynamics.hpp"
#include "blocks/robotics/robot/kinematics.hpp"
#include "blocks/robotics/robot/robot.hpp"
#include "engine/error.hpp"
#include "engine/load/json_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto doc = blockrun::parse_json_text(text, "fuzz_robot.json");
    const blockrun::robot::Robot robot = blockrun::robot::robot_from_json(doc->json(), "", "fuzz_robot.json");
    blockrun::robot::Kinematics kinematics(robot);
    blockrun::robot::Dynamics dynamics(robot);
    const int n = robot.dof();
    Eigen::MatrixXd B(n, n);
    for (const double value : {0.0, 1.0}) {
      const Eigen::VectorXd q = Eigen::VectorXd::Constant(n, value);
      kinematics.update(q);
      dynamics.inertia_matrix(q, B);
    }
  } catch (const blockrun::Error&) {
  }
  return 0;
}

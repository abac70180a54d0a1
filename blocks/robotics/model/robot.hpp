// A serial robot described by Denavit-Hartenberg parameters (spec section 5).
// A plain library: it knows nothing of blocks or of the engine's internals.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/expression.hpp"

namespace blockrun::robot {

enum class Convention { Standard, Modified };
enum class JointType { Revolute, Prismatic };

struct Joint {
  JointType type = JointType::Revolute;
  // The DH parameters. For a revolute joint `theta` is fixed at 0 and the joint's variable is
  // theta = scale*q + offset; for a prismatic joint `d` is fixed at 0 and d = scale*q + offset.
  // In the modified convention `a` and `alpha` are Craig's a_{i-1} and alpha_{i-1}.
  double a = 0, alpha = 0, d = 0, theta = 0;
  double scale = 1, offset = 0;
  double q_min = -std::numeric_limits<double>::infinity();
  double q_max = std::numeric_limits<double>::infinity();
  bool has_limits = false;
  // Dynamics: the link this joint moves, in DH frame i (after A_i).
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the centre of mass
  bool has_inertia = false;                           // mass, com or inertia was given
};

struct Robot {
  std::string name;
  Convention convention = Convention::Standard;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  std::vector<Joint> joints;
  Eigen::Vector3d gravity{0, 0, -9.81};

  int dof() const { return static_cast<int>(joints.size()); }
};

// Builds a robot from its JSON object (spec section 5). `source` names where it came from (a
// file path, or "diagram.json: robots.scara") for error messages. Refuses (throws
// blockrun::Error naming robot, joint and field) anything that does not make sense.
// The robot's name is `name` (the name the diagram gives it) or, if that is empty, the file's
// optional "name". Numbers may be expressions ("-pi/2"); `scope` gives their `$NAME`s (none in a
// robot file). Every location is in Where::field: "robot 'scara', joint 3, field 'limits'".
// Joint limits are limits of q (not of theta or d); "inf"/"-inf" is accepted there only.
Robot robot_from_json(const nlohmann::ordered_json& definition, const std::string& name,
                      const std::string& source, const ExpressionScope& scope = empty_scope());

// Reads a robot file. An empty `name` takes the file's "name", else the file's stem.
Robot robot_from_file(const std::string& path, const std::string& name);

}  // namespace blockrun::robot

// A serial robot (docs/diagram-format.md#5-robots): Denavit-Hartenberg joints, or joints that are each a fixed
// transform followed by a motion about or along a unit axis (URDF robots, docs/diagram-format.md#51-urdf-robots).
// A plain library: it knows nothing of blocks or of the engine's internals.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/error.hpp"
#include "engine/expression.hpp"

namespace blockrun::robot {

// How a joint's transform A_i is built (one convention for the whole robot):
//   Standard, Modified: the DH conventions of docs/diagram-format.md#5-robots;
//   Axis: A_i = origin_i * Motion(axis_i, v_i), a fixed transform followed by a rotation by v_i about
//     (revolute) or a translation by v_i along (prismatic) the unit axis `axis` of the joint frame
//     (URDF's joint: origin, then motion). Frame i is the frame after the motion (URDF's child link
//     frame), the joint's axis passes through its origin, and a DH joint is the special case
//     origin = Rotx(alpha_{i-1}) Transx(a_{i-1}) (modified DH), axis = z.
enum class Convention { Standard, Modified, Axis };
enum class JointType { Revolute, Prismatic };

struct Joint {
  JointType type = JointType::Revolute;
  // The DH parameters. For a revolute joint `theta` is fixed at 0 and the joint's variable is
  // theta = scale*q + offset; for a prismatic joint `d` is fixed at 0 and d = scale*q + offset.
  // In the modified convention `a` and `alpha` are Craig's a_{i-1} and alpha_{i-1}.
  double a = 0, alpha = 0, d = 0, theta = 0;
  double scale = 1, offset = 0;
  // Convention::Axis: the fixed transform before the motion and the motion's unit axis, in the
  // frame after `origin` (the DH fields above are unused there).
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  std::string name;  // the joint's name where the robot file gives one (URDF), else ""
  double q_min = -std::numeric_limits<double>::infinity();
  double q_max = std::numeric_limits<double>::infinity();
  bool has_limits = false;
  // Dynamics: the link this joint moves, in frame i (after A_i: DH frame i, or URDF's link frame).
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

// Builds a robot from its JSON object (docs/diagram-format.md#5-robots). `source` names where it came from (a
// file path, or "diagram.json: robots.scara") for error messages. Refuses (throws
// blockrun::Error naming robot, joint and field) anything that does not make sense.
// The robot's name is `name` (the name the diagram gives it) or, if that is empty, the file's
// optional "name". Numbers may be expressions ("-pi/2"); `scope` gives their `$NAME`s (none in a
// robot file). Every location is in Where::field: "robot 'scara', joint 3, field 'limits'".
// Joint limits are limits of q (not of theta or d); "inf"/"-inf" is accepted there only.
// `written` says where the definition's members are written (Definition::written), when known: a
// URDF robot's `urdf`, `base_link` and `tip_link` that do not fit the file are refused there.
Robot robot_from_json(const nlohmann::ordered_json& definition, const std::string& name,
                      const std::string& source, const ExpressionScope& scope = empty_scope(),
                      const std::map<std::string, Where>& written = {});

// Reads a robot file: a JSON robot, or a URDF file (a name ending in .urdf, see robot_from_urdf).
// An empty `name` takes the file's "name" (URDF: the robot's name), else the file's stem.
Robot robot_from_file(const std::string& path, const std::string& name);

// A robot from a URDF file (docs/diagram-format.md#51-urdf-robots), the chain from `base_link` (empty: the root link) to
// `tip_link` (empty: the only leaf). Parsed by urdfdom (ROS's parser) after a well-formedness check
// with tinyxml2 (whose errors carry the line); every refusal names the file, the line where it is
// known, and the joint or link. Fixed joints fold into the next joint's origin (or the tool), and
// the inertials of the links they carry fold into the link before them.
// A robot definition {"urdf": path, "base_link", "tip_link", "gravity"} in robot_from_json reads
// the file through this function (the path as given: the diagram reader makes it absolute).
// What is wrong in the file is refused at its line; a `urdf` that cannot be opened, and a
// `base_link` or `tip_link` that names no link of the file (or a tip not below the base), where
// `written` says the definition gives them (a diagram's line), else in the file.
Robot robot_from_urdf(const std::string& path, const std::string& name, const std::string& base_link = {},
                      const std::string& tip_link = {},
                      const Eigen::Vector3d& gravity = Eigen::Vector3d(0, 0, -9.81),
                      const std::map<std::string, Where>& written = {});

}  // namespace blockrun::robot

// Reading and checking a robot (docs/diagram-format.md#5-robots). Every refusal names the robot, the joint
// (1-based) and the field in Where::field, and says what was probably meant.
#include "blocks/robotics/robot/robot.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "engine/error.hpp"
#include "engine/load/json_source.hpp"

namespace blockrun::robot {

namespace {

using Json = nlohmann::ordered_json;

const std::vector<std::string> kRobotKeys = {"name", "convention", "base", "tool", "joints", "gravity",
                                             "comment"};
const std::vector<std::string> kJointKeys = {"type",   "a",      "alpha", "d",    "theta",   "scale",
                                             "offset", "limits", "mass",  "com",  "inertia", "comment"};
const std::vector<std::string> kTransformKeys = {"translation", "rpy", "matrix", "comment"};
const std::vector<std::string> kConventions = {"standard", "modified"};
const std::vector<std::string> kJointTypes = {"revolute", "prismatic"};

std::string kind_of(const Json& value) {
  if (value.is_null()) return "null";
  if (value.is_boolean()) return "a boolean";
  if (value.is_number()) return "a number";
  if (value.is_string()) return "a string";
  if (value.is_array()) return "an array";
  return "an object";
}

std::string ten_digits(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

// Where a value sits: the robot, the joint (1-based, 0 for the robot itself) and the field.
class Context {
 public:
  Context(const std::string& source, const std::string& robot, const ExpressionScope& scope)
      : source_(source), robot_(robot), scope_(scope) {}

  Where at(int joint, const std::string& field) const {
    std::string text = "robot '" + robot_ + "'";
    if (joint > 0) text += ", joint " + std::to_string(joint);
    if (!field.empty()) text += ", field '" + field + "'";
    Where where;
    where.file = source_;
    where.field = text;
    return where;
  }

  [[noreturn]] void refuse(int joint, const std::string& field, const std::string& message,
                           const std::string& hint = {}) const {
    throw Error(message, at(joint, field), hint);
  }

  const ExpressionScope& scope() const { return scope_; }

 private:
  const std::string& source_;
  const std::string& robot_;
  const ExpressionScope& scope_;
};

void require_object(const Json& value, const Context& ctx, int joint, const std::string& field) {
  if (!value.is_object())
    ctx.refuse(joint, field, "expected an object, got " + kind_of(value));
}

void refuse_unknown_keys(const Json& object, const std::vector<std::string>& allowed, const Context& ctx,
                         int joint, const std::string& prefix) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    ctx.refuse(joint, prefix + key, "unknown key '" + key + "'", did_you_mean(key, allowed));
  }
}

// A number: a finite JSON number or an expression string ("-pi/2"); infinity only for limits.
double number(const Json& value, const Context& ctx, int joint, const std::string& field,
              bool allow_inf = false) {
  if (value.is_number()) {
    const double x = value.get<double>();
    if (!std::isfinite(x))
      ctx.refuse(joint, field, "the number is not finite",
                 allow_inf ? "write infinity as \"inf\" or \"-inf\"" : "write a finite number");
    return x;
  }
  if (value.is_string()) {
    try {
      return evaluate_expression(value.get<std::string>(), ctx.scope(), allow_inf);
    } catch (const Error& e) {
      throw e.with_where(ctx.at(joint, field));
    }
  }
  ctx.refuse(joint, field, "expected a number, got " + kind_of(value),
             "write a number or an expression such as \"-pi/2\"");
}

Eigen::Vector3d vector3(const Json& value, const Context& ctx, int joint, const std::string& field) {
  if (!value.is_array() || value.size() != 3)
    ctx.refuse(joint, field, "expected an array of 3 numbers, got " + kind_of(value) +
                                 (value.is_array() ? " of " + std::to_string(value.size()) : ""),
               "write [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v(i) = number(value[i], ctx, joint, field + "[" + std::to_string(i + 1) + "]");
  return v;
}

// A rows x cols matrix written row by row, as an array of arrays.
Eigen::MatrixXd matrix(const Json& value, int rows, int cols, const Context& ctx, int joint,
                       const std::string& field) {
  const std::string shape = std::to_string(rows) + "x" + std::to_string(cols);
  const auto refuse_shape = [&] {
    ctx.refuse(joint, field, "expected a " + shape + " matrix (an array of " + std::to_string(rows) +
                                 " rows of " + std::to_string(cols) + " numbers)");
  };
  if (!value.is_array() || static_cast<int>(value.size()) != rows) refuse_shape();
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    if (!value[r].is_array() || static_cast<int>(value[r].size()) != cols) refuse_shape();
    for (int c = 0; c < cols; ++c)
      m(r, c) = number(value[r][c], ctx, joint,
                       field + "[" + std::to_string(r + 1) + "][" + std::to_string(c + 1) + "]");
  }
  return m;
}

// R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy(2), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy(1), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy(0), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// `base` or `tool`: { "translation": [x,y,z], "rpy": [roll,pitch,yaw] } or { "matrix": 4x4 }.
Eigen::Isometry3d transform(const Json& value, const Context& ctx, const std::string& field) {
  require_object(value, ctx, 0, field);
  refuse_unknown_keys(value, kTransformKeys, ctx, 0, field + ".");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (value.contains("matrix")) {
    if (value.contains("translation") || value.contains("rpy"))
      ctx.refuse(0, field, "both 'matrix' and 'translation'/'rpy' are given",
                 "give either a 4x4 'matrix' or 'translation' and 'rpy'");
    const std::string where = field + ".matrix";
    const Eigen::Matrix4d m = matrix(value["matrix"], 4, 4, ctx, 0, where);
    const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
    if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-12)
      ctx.refuse(0, where, "the last row must be [0, 0, 0, 1]");
    if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-9) || r.determinant() < 0)
      ctx.refuse(0, where, "the upper-left 3x3 block is not a rotation (orthonormal, determinant +1)",
                 "a rigid transform is meant; 'rpy' may be easier to write");
    t.matrix() = m;
    return t;
  }
  if (value.contains("translation")) t.translation() = vector3(value["translation"], ctx, 0, field + ".translation");
  if (value.contains("rpy")) t.linear() = rotation_from_rpy(vector3(value["rpy"], ctx, 0, field + ".rpy"));
  return t;
}

// One of `choices`, with a did-you-mean.
std::string choice(const Json& value, const std::vector<std::string>& choices, const Context& ctx, int joint,
                   const std::string& field) {
  if (!value.is_string())
    ctx.refuse(joint, field, "expected a string, got " + kind_of(value), "one of: " + join(choices));
  const std::string text = value.get<std::string>();
  if (std::find(choices.begin(), choices.end(), text) == choices.end())
    ctx.refuse(joint, field, "unknown " + field + " '" + text + "'", did_you_mean(text, choices));
  return text;
}

void read_limits(const Json& value, Joint& joint, const Context& ctx, int index) {
  if (!value.is_array() || value.size() != 2)
    ctx.refuse(index, "limits", "expected [min, max], got " + kind_of(value) +
                                    (value.is_array() ? " of " + std::to_string(value.size()) : ""),
               "write [min, max], e.g. [\"-pi/2\", \"pi/2\"] or [\"-inf\", \"inf\"]");
  joint.q_min = number(value[0], ctx, index, "limits", true);
  joint.q_max = number(value[1], ctx, index, "limits", true);
  if (joint.q_min > joint.q_max)
    ctx.refuse(index, "limits",
               "min " + ten_digits(joint.q_min) + " is greater than max " + ten_digits(joint.q_max),
               "limits are [min, max]: did you mean [" + ten_digits(joint.q_max) + ", " +
                   ten_digits(joint.q_min) + "]?");
  joint.has_limits = true;
}

// The link's inertia about its centre of mass is physical when it is symmetric, its principal
// moments (eigenvalues) are >= 0, and no principal moment exceeds the sum of the other two
// (I1 + I2 >= I3: a flat plate has equality, a thin rod I1 = 0, I2 = I3). All to a tolerance
// relative to the matrix's largest entry: inertias are usually written with 6 or 7 significant
// digits, so a plate's equality holds only to that. The zero matrix (a point mass, or with mass 0
// a massless link) is physical; so is a singular one (a thin rod).
constexpr double kInertiaTolerance = 1e-6;

void check_inertia(const Eigen::Matrix3d& inertia, const Context& ctx, int index) {
  const double scale = inertia.cwiseAbs().maxCoeff();
  const double tolerance = kInertiaTolerance * scale;
  int worst_r = 0, worst_c = 0;
  double asymmetry = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = r + 1; c < 3; ++c)
      if (std::abs(inertia(r, c) - inertia(c, r)) > asymmetry) {
        asymmetry = std::abs(inertia(r, c) - inertia(c, r));
        worst_r = r;
        worst_c = c;
      }
  if (asymmetry > tolerance) {
    const auto entry = [&](int r, int c) {
      return "inertia[" + std::to_string(r + 1) + "][" + std::to_string(c + 1) + "] = " + ten_digits(inertia(r, c));
    };
    ctx.refuse(index, "inertia",
               "the inertia matrix is not symmetric: " + entry(worst_r, worst_c) + " but " + entry(worst_c, worst_r),
               "inertia[i][j] must equal inertia[j][i]");
  }
  const Eigen::Matrix3d symmetric = (inertia + inertia.transpose()) / 2;
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(symmetric, Eigen::EigenvaluesOnly).eigenvalues();
  const std::string moments =
      "principal moments (eigenvalues) " + ten_digits(m(0)) + ", " + ten_digits(m(1)) + ", " + ten_digits(m(2));
  if (m(0) < -tolerance)
    ctx.refuse(index, "inertia", "the inertia matrix has a negative principal moment: " + moments,
               "an inertia about the centre of mass is positive semi-definite (all principal moments >= 0)");
  // Ascending, so the one inequality that can fail is m0 + m1 >= m2.
  if (m(0) + m(1) < m(2) - tolerance)
    ctx.refuse(index, "inertia",
               "the inertia matrix breaks the triangle inequality: " + moments + ", and " + ten_digits(m(0)) +
                   " + " + ten_digits(m(1)) + " < " + ten_digits(m(2)),
               "no rigid body has a principal moment larger than the sum of the other two (a flat plate has "
               "I3 = I1 + I2)");
}

void read_dynamics(const Json& value, Joint& joint, const Context& ctx, int index) {
  if (value.contains("mass")) {
    joint.mass = number(value["mass"], ctx, index, "mass");
    if (joint.mass < 0)
      ctx.refuse(index, "mass", "mass " + ten_digits(joint.mass) + " is negative", "a mass is >= 0 (kg)");
    joint.has_inertia = true;
  }
  if (value.contains("com")) {
    joint.com = vector3(value["com"], ctx, index, "com");
    joint.has_inertia = true;
  }
  if (value.contains("inertia")) {
    joint.inertia = matrix(value["inertia"], 3, 3, ctx, index, "inertia");
    check_inertia(joint.inertia, ctx, index);
    joint.has_inertia = true;
  }
}

Joint read_joint(const Json& value, const Context& ctx, int index) {
  require_object(value, ctx, index, "");
  refuse_unknown_keys(value, kJointKeys, ctx, index, "");
  Joint joint;
  if (!value.contains("type"))
    ctx.refuse(index, "type", "the joint has no 'type'", "one of: " + join(kJointTypes));
  joint.type = choice(value["type"], kJointTypes, ctx, index, "type") == "revolute" ? JointType::Revolute
                                                                                      : JointType::Prismatic;
  // The joint variable is theta (revolute) or d (prismatic); a constant part is its offset.
  const char* variable = joint.type == JointType::Revolute ? "theta" : "d";
  if (value.contains(variable))
    ctx.refuse(index, variable,
               std::string("'") + variable + "' is the variable of a " +
                   (joint.type == JointType::Revolute ? "revolute" : "prismatic") + " joint (" + variable +
                   " = scale*q + offset), not a constant",
               std::string("use 'offset' for a constant ") + variable);

  const auto read = [&](const char* field, double& into) {
    if (value.contains(field)) into = number(value[field], ctx, index, field);
  };
  read("a", joint.a);
  read("alpha", joint.alpha);
  read("d", joint.d);
  read("theta", joint.theta);
  read("scale", joint.scale);
  read("offset", joint.offset);
  if (joint.scale == 0)
    ctx.refuse(index, "scale", "scale 0 makes the joint unable to move", "scale is usually 1, or -1 to reverse it");
  if (value.contains("limits")) read_limits(value["limits"], joint, ctx, index);
  read_dynamics(value, joint, ctx, index);
  return joint;
}

}  // namespace

namespace {

const std::vector<std::string> kUrdfKeys = {"urdf", "base_link", "tip_link", "gravity", "name", "comment"};

bool ends_with_urdf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".urdf";
}

// { "urdf": path, "base_link", "tip_link", "gravity" } (docs/diagram-format.md#51-urdf-robots).
Robot urdf_robot(const Json& definition, const std::string& name, const Context& ctx,
                 const std::map<std::string, Where>& written) {
  refuse_unknown_keys(definition, kUrdfKeys, ctx, 0, "");
  const auto text = [&](const char* key) -> std::string {
    if (!definition.contains(key)) return "";
    if (!definition[key].is_string()) ctx.refuse(0, key, std::string("expected a string, got ") + kind_of(definition[key]));
    return definition[key].get<std::string>();
  };
  const std::string path = text("urdf");
  if (path.empty()) ctx.refuse(0, "urdf", "the URDF file's path is empty", "write \"urdf\": \"robots/arm.urdf\"");
  Eigen::Vector3d gravity(0, 0, -9.81);
  if (definition.contains("gravity")) gravity = vector3(definition["gravity"], ctx, 0, "gravity");
  std::string robot_name = name;
  if (robot_name.empty()) robot_name = text("name");
  return robot_from_urdf(path, robot_name, text("base_link"), text("tip_link"), gravity, written);
}

}  // namespace

Robot robot_from_json(const nlohmann::ordered_json& definition, const std::string& name,
                      const std::string& source, const ExpressionScope& scope,
                      const std::map<std::string, Where>& written) {
  if (definition.is_object() && definition.contains("urdf")) {
    const std::string label = name.empty() ? "robot" : name;
    return urdf_robot(definition, name, Context(source, label, scope), written);
  }
  Robot robot;
  if (definition.is_object() && definition.contains("name") && definition["name"].is_string())
    robot.name = definition["name"].get<std::string>();
  if (!name.empty()) robot.name = name;
  if (robot.name.empty()) robot.name = "robot";

  const Context ctx(source, robot.name, scope);
  require_object(definition, ctx, 0, "");
  refuse_unknown_keys(definition, kRobotKeys, ctx, 0, "");
  if (definition.contains("name") && !definition["name"].is_string())
    ctx.refuse(0, "name", "expected a string, got " + kind_of(definition["name"]));
  if (definition.contains("convention"))
    robot.convention = choice(definition["convention"], kConventions, ctx, 0, "convention") == "standard"
                           ? Convention::Standard
                           : Convention::Modified;
  if (definition.contains("base")) robot.base = transform(definition["base"], ctx, "base");
  if (definition.contains("tool")) robot.tool = transform(definition["tool"], ctx, "tool");
  if (definition.contains("gravity")) robot.gravity = vector3(definition["gravity"], ctx, 0, "gravity");

  if (!definition.contains("joints"))
    ctx.refuse(0, "joints", "the robot has no 'joints'", "list the joints' DH parameters, base outwards");
  const Json& joints = definition["joints"];
  if (!joints.is_array())
    ctx.refuse(0, "joints", "expected an array of joints, got " + kind_of(joints));
  if (joints.empty()) ctx.refuse(0, "joints", "the robot has no joints", "a robot has at least one joint");
  // Dynamics makes n x n matrices: a file of n joints must not cost n^2 (1024 joints: 8 MB).
  constexpr std::size_t kMaxRobotJoints = 1024;
  if (joints.size() > kMaxRobotJoints)
    ctx.refuse(0, "joints", "the robot has " + std::to_string(joints.size()) + " joints, more than " +
                                std::to_string(kMaxRobotJoints),
               "a serial chain of more joints than this is not a manipulator");
  for (std::size_t i = 0; i < joints.size(); ++i)
    robot.joints.push_back(read_joint(joints[i], ctx, static_cast<int>(i) + 1));
  return robot;
}

Robot robot_from_file(const std::string& path, const std::string& name) {
  if (ends_with_urdf(path)) return robot_from_urdf(path, name);
  // The diagrams' JSON reader: line and column in its refusals, duplicate keys refused, and
  // nesting deeper than kMaxJsonDepth refused before it costs anything.
  const auto document = parse_json_file(path);
  const Json definition = document->json();
  std::string robot_name = name;
  if (robot_name.empty() && !(definition.is_object() && definition.contains("name")))
    robot_name = std::filesystem::path(path).stem().string();
  return robot_from_json(definition, robot_name, path);
}

}  // namespace blockrun::robot

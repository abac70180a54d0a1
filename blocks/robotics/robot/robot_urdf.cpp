// Reading a URDF robot (docs/diagram-format.md#51-urdf-robots). urdfdom, the parser ROS uses, reads the file; tinyxml2 reads it
// first, for what urdfdom does not say: the line of a malformed file's error and the line of each
// <joint> and <link>, so that every refusal points into the file.
#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <console_bridge/console.h>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

#include "blocks/robotics/robot/robot.hpp"
#include "engine/error.hpp"

namespace blockrun::robot {

namespace {

// urdfdom reports through console_bridge, a process-wide logger: while one file is parsed its
// errors are collected here (under a lock), not printed.
class Collector : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex& parser_mutex() {
  static std::mutex m;
  return m;
}

// Where each <joint name=...> and <link name=...> directly under <robot> is written.
struct Lines {
  std::map<std::string, int> joints, links;
};

class Reader {
 public:
  Reader(std::string path, std::string robot) : path_(std::move(path)), robot_(std::move(robot)) {}

  Where at(int line, const std::string& field = {}) const {
    Where w = Where::in_file(path_, line);
    w.field = "robot '" + robot_ + "'" + (field.empty() ? "" : ", " + field);
    return w;
  }
  Where at_joint(const std::string& joint) const {
    const auto found = lines.joints.find(joint);
    return at(found == lines.joints.end() ? 0 : found->second, "joint '" + joint + "'");
  }
  Where at_link(const std::string& link) const {
    const auto found = lines.links.find(link);
    return at(found == lines.links.end() ? 0 : found->second, "link '" + link + "'");
  }
  void set_robot(const std::string& name) { robot_ = name; }

  Lines lines;

 private:
  std::string path_;
  std::string robot_;
};

Eigen::Isometry3d isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return t;
}

// A rigid body's mass, centre of mass and inertia about it, in some frame.
struct Body {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

// The link's URDF inertial in the link frame: com = the inertial origin's position, inertia
// R_in I R_in^T (URDF gives I in the inertial frame, rotated by the origin's rpy).
Body link_body(const urdf::Link& link) {
  Body body;
  if (!link.inertial) return body;
  const urdf::Inertial& in = *link.inertial;
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Isometry3d origin = isometry(in.origin);
  body.mass = in.mass;
  body.com = origin.translation();
  body.inertia = origin.linear() * I * origin.linear().transpose();
  return body;
}

// Adds `part`, given in a frame X (child) seen from the body's frame, to `body` (a composite
// rigid body): masses add, the com is their weighted mean, inertias move to it (parallel axes).
void add_body(Body& body, const Body& part, const Eigen::Isometry3d& X) {
  if (part.mass == 0 && part.inertia.isZero(0)) return;
  const Eigen::Vector3d c2 = X * part.com;
  const Eigen::Matrix3d I2 = X.linear() * part.inertia * X.linear().transpose();
  const double M = body.mass + part.mass;
  const Eigen::Vector3d c = M > 0 ? Eigen::Vector3d((body.mass * body.com + part.mass * c2) / M) : body.com;
  const auto shift = [](double m, const Eigen::Vector3d& d) {
    return Eigen::Matrix3d(m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  body.inertia = body.inertia + shift(body.mass, body.com - c) + I2 + shift(part.mass, c2 - c);
  body.mass = M;
  body.com = c;
}

std::string joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

// The first name urdfdom's message quotes ("... joint [elbow] ..." or "link 'x'"), if any.
std::string quoted_name(const std::string& message) {
  for (const auto& [open, close] : {std::pair{'[', ']'}, std::pair{'\'', '\''}, std::pair{'"', '"'}}) {
    const auto a = message.find(open);
    if (a == std::string::npos) continue;
    const auto b = message.find(close, a + 1);
    if (b != std::string::npos && b > a + 1) return message.substr(a + 1, b - a - 1);
  }
  return "";
}

std::vector<std::string> link_names(const urdf::ModelInterface& model) {
  std::vector<std::string> names;
  for (const auto& [name, link] : model.links_) names.push_back(name);
  return names;
}

void collect_leaves(const urdf::Link& link, std::vector<std::string>& leaves, std::string& branching) {
  if (link.child_links.empty()) leaves.push_back(link.name);
  if (link.child_links.size() > 1 && branching.empty()) branching = link.name;
  for (const auto& child : link.child_links) collect_leaves(*child, leaves, branching);
}

}  // namespace

Robot robot_from_urdf(const std::string& path, const std::string& name, const std::string& base_link,
                      const std::string& tip_link, const Eigen::Vector3d& gravity,
                      const std::map<std::string, Where>& written) {
  Reader reader(path, name.empty() ? "robot" : name);
  // Where the definition gives `key` (its line in the diagram or robot file), if it is known.
  const auto written_at = [&](const std::string& key) -> std::optional<Where> {
    const auto found = written.find(key);
    if (found == written.end() || found->second.file.empty()) return std::nullopt;
    Where w = found->second;
    w.field = "robot '" + (name.empty() ? std::string("robot") : name) + "', field '" + key + "'";
    return w;
  };
  std::ifstream in(path);
  if (!in) {
    if (const auto w = written_at("urdf"))
      throw Error("cannot open the URDF file '" + path + "'", *w, "the path is relative to the folder of the file that names it");
    throw Error("cannot open the URDF file", Where::in_file(path));
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();

  // Well-formed XML, with the line of the first error; the lines of joints and links.
  tinyxml2::XMLDocument xml;
  if (xml.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS)
    throw Error(std::string("the URDF file is not well-formed XML: ") + xml.ErrorName() +
                    (xml.ErrorStr() ? std::string(" (") + xml.ErrorStr() + ")" : ""),
                Where::in_file(path, xml.ErrorLineNum()));
  const tinyxml2::XMLElement* root = xml.FirstChildElement("robot");
  if (!root)
    throw Error("the URDF file has no <robot> element", Where::in_file(path, 1),
                "a URDF file is <robot name=\"...\"> with <link> and <joint> elements");
  for (const auto* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* element_name = e->Attribute("name");
    if (!element_name) continue;
    if (std::string(e->Name()) == "joint") reader.lines.joints.emplace(element_name, e->GetLineNum());
    if (std::string(e->Name()) == "link") reader.lines.links.emplace(element_name, e->GetLineNum());
  }
  if (name.empty() && root->Attribute("name")) reader.set_robot(root->Attribute("name"));

  urdf::ModelInterfaceSharedPtr model;
  std::vector<std::string> messages;
  {
    std::lock_guard<std::mutex> lock(parser_mutex());
    Collector collector;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&collector);
    try {
      model = urdf::parseURDF(text);
    } catch (const std::exception& e) {
      collector.messages.push_back(e.what());
    }
    console_bridge::useOutputHandler(previous);
    messages = collector.messages;
  }
  if (!model) {
    // urdfdom's messages carry no line: find the joint or link they name.
    std::string message = messages.empty() ? "urdfdom could not read it" : messages.front();
    Where where = Where::in_file(path);
    for (const std::string& m : messages) {
      const std::string quoted = quoted_name(m);
      if (reader.lines.joints.count(quoted)) {
        where = reader.at_joint(quoted);
        message = m;
        break;
      }
      if (reader.lines.links.count(quoted)) {
        where = reader.at_link(quoted);
        message = m;
        break;
      }
    }
    std::string all;
    for (std::size_t i = 1; i < messages.size(); ++i) all += (i > 1 ? "; " : "") + messages[i];
    throw Error("the URDF file is refused by urdfdom: " + message, where, all.empty() ? "" : "urdfdom also says: " + all);
  }

  Robot robot;
  robot.name = name.empty() ? (model->getName().empty() ? "robot" : model->getName()) : name;
  reader.set_robot(robot.name);
  robot.convention = Convention::Axis;
  robot.gravity = gravity;
  const std::vector<std::string> links = link_names(*model);

  // The file's links in the order it writes them, for a message: the first 12, then how many more.
  const auto links_text = [&] {
    std::vector<std::string> in_order = links;
    const auto line_of = [&](const std::string& link) {
      const auto found = reader.lines.links.find(link);
      return found == reader.lines.links.end() ? 0 : found->second;
    };
    std::stable_sort(in_order.begin(), in_order.end(),
                     [&](const std::string& a, const std::string& b) { return line_of(a) < line_of(b); });
    constexpr std::size_t kShown = 12;
    if (in_order.size() <= kShown) return join(in_order);
    return join(std::vector<std::string>(in_order.begin(), in_order.begin() + kShown)) + ", ... (" +
           std::to_string(in_order.size() - kShown) + " more)";
  };
  // A link the definition names: a name the file lacks is the definition's mistake, refused where
  // it is written when that is known.
  const auto find_link = [&](const std::string& link_name, const std::string& field) {
    urdf::LinkConstSharedPtr link = model->getLink(link_name);
    if (!link)
      throw Error("unknown link '" + link_name + "': the URDF file " + path + " has the links " + links_text(),
                  written_at(field).value_or(reader.at(0, "field '" + field + "'")), did_you_mean(link_name, links));
    return link;
  };
  urdf::LinkConstSharedPtr base = base_link.empty() ? model->getRoot() : find_link(base_link, "base_link");
  urdf::LinkConstSharedPtr tip;
  if (!tip_link.empty()) {
    tip = find_link(tip_link, "tip_link");
  } else {
    std::vector<std::string> leaves;
    std::string branching;
    collect_leaves(*base, leaves, branching);
    if (leaves.size() != 1)
      throw Error("the tree branches at link '" + branching + "', so the chain's end is not known",
                  reader.at_link(branching), "give \"tip_link\", one of the leaves: " + join(leaves));
    tip = model->getLink(leaves.front());
  }

  // The chain, tip upwards to base.
  std::vector<urdf::JointConstSharedPtr> chain;
  for (urdf::LinkConstSharedPtr link = tip; link != base;) {
    if (!link->parent_joint)
      throw Error("link '" + tip->name + "' is not below base_link '" + base->name + "' in the URDF file " + path,
                  written_at(tip_link.empty() ? "base_link" : "tip_link").value_or(reader.at_link(tip->name)),
                  "tip_link must be a descendant of base_link (the root is '" + model->getRoot()->name + "')");
    chain.push_back(link->parent_joint);
    link = model->getLink(link->parent_joint->parent_link_name);
  }
  std::reverse(chain.begin(), chain.end());

  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed transforms not yet placed
  Body body;  // the composite body of the last moving joint's link
  std::vector<std::string> fixed_names;
  const auto finish_link = [&]() {
    if (robot.joints.empty()) return;
    Joint& last = robot.joints.back();
    last.mass = body.mass;
    last.com = body.com;
    last.inertia = 0.5 * (body.inertia + body.inertia.transpose());
    last.has_inertia = body.mass > 0 || !body.inertia.isZero(0);
  };
  for (const urdf::JointConstSharedPtr& uj : chain) {
    const std::string& joint_name = uj->name;
    if (uj->mimic)
      throw Error("mimic joints are not supported (this one follows joint '" + uj->mimic->joint_name + "')",
                  reader.at_joint(joint_name), "give every joint of the chain its own variable, or choose another tip_link");
    const int type = uj->type;
    if (type == urdf::Joint::FLOATING || type == urdf::Joint::PLANAR || type == urdf::Joint::UNKNOWN)
      throw Error("a " + joint_type_name(type) + " joint is not a joint of a serial arm", reader.at_joint(joint_name),
                  "the chain's joints are revolute, continuous, prismatic or fixed");
    pending = pending * isometry(uj->parent_to_joint_origin_transform);
    const urdf::LinkConstSharedPtr child = model->getLink(uj->child_link_name);
    if (type == urdf::Joint::FIXED) {
      fixed_names.push_back(joint_name);
      if (!robot.joints.empty()) add_body(body, link_body(*child), pending);
      continue;
    }
    finish_link();
    Joint joint;
    joint.name = joint_name;
    joint.type = type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
    joint.origin = pending;
    const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    if (!(axis.norm() > 1e-12) || !axis.allFinite())
      throw Error("the joint's axis is zero", reader.at_joint(joint_name), "write <axis xyz=\"0 0 1\"/> or another direction");
    joint.axis = axis.normalized();
    if (type != urdf::Joint::CONTINUOUS && uj->limits) {
      joint.q_min = uj->limits->lower;
      joint.q_max = uj->limits->upper;
      if (joint.q_min > joint.q_max)
        throw Error("limit lower " + number_text(joint.q_min) + " is above upper " + number_text(joint.q_max),
                    reader.at_joint(joint_name), "swap lower and upper");
      joint.has_limits = true;
    }
    robot.joints.push_back(joint);
    pending.setIdentity();
    body = link_body(*child);
  }
  finish_link();
  if (robot.joints.empty())
    throw Error("the chain from link '" + base->name + "' to link '" + tip->name + "' has no moving joint" +
                    (fixed_names.empty() ? "" : " (" + join(fixed_names) + (fixed_names.size() == 1 ? " is" : " are") + " fixed)"),
                fixed_names.empty() ? reader.at_link(tip->name) : reader.at_joint(fixed_names.front()),
                "a robot needs at least one revolute, continuous or prismatic joint between base_link and tip_link");
  robot.tool = pending;
  return robot;
}

}  // namespace blockrun::robot

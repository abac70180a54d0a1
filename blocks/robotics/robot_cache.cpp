#include "blocks/robotics/robot_cache.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>

namespace blockrun::blocks {

namespace {
struct Cache {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const robot::Robot>> models;
};
Cache& cache() {
  static Cache c;
  return c;
}
}  // namespace

std::shared_ptr<const robot::Robot> cached_robot(const Definition& ref) {
  std::string key = ref.name;
  key += '\n';
  key += ref.source;
  key += '\n';
  key += ref.value.dump();
  if (ref.value.is_object() && ref.value.contains("urdf") && ref.value["urdf"].is_string()) {
    std::error_code ec;  // an edited URDF file is read afresh
    const auto stamp = std::filesystem::last_write_time(ref.value["urdf"].get<std::string>(), ec);
    if (!ec) key += '\n' + std::to_string(stamp.time_since_epoch().count());
  }
  Cache& c = cache();
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    if (auto found = c.models.find(key); found != c.models.end()) return found->second;
  }
  auto model = std::make_shared<const robot::Robot>(robot::robot_from_json(ref.value, ref.name, ref.source, empty_scope(), ref.written));
  std::lock_guard<std::mutex> lock(c.mutex);
  if (c.models.size() > 256) c.models.clear();  // a long-lived process editing robots: stay small
  return c.models.emplace(std::move(key), std::move(model)).first->second;
}

std::shared_ptr<SharedChain> shared_chain(const robot::Robot* model, const robot::Kinematics& kinematics,
                                          const double* q_buffer) {
  // The model is the cache's (one object per robot definition), so its address names the robot.
  std::string key = std::to_string(reinterpret_cast<std::uintptr_t>(q_buffer)) + "/" +
                    std::to_string(reinterpret_cast<std::uintptr_t>(model));
  key += "|task";
  for (auto c : kinematics.task_coordinates()) key += robot::task_name(c);
  return shared_by_key<SharedChain>(key, [&] { return std::make_shared<SharedChain>(kinematics); });
}

std::string euler_singularity_message() {
  return "the end effector reached pitch = +-pi/2, where the Z-Y-X Euler angles are singular (roll and yaw "
         "are not defined there and their Jacobian rows are infinite); use the geometric Jacobian and "
         "PoseError for such orientations, or keep the path away from pitch = +-pi/2";
}

void add_robot_definitions(Registry& registry) {
  if (registry.find_definitions("robots")) return;
  DefinitionSection robots;
  robots.key = "robots";
  robots.entry = "robot";
  robots.doc = "named robots: an inline robot, or the path of a robot file (JSON) or of a URDF file";
  robots.file_formats = {{".urdf", "urdf"}};
  robots.path_members = {"urdf"};
  robots.check = [](const Definition& definition) { (void)cached_robot(definition); };
  registry.add_definitions(std::move(robots));
}

ParamSpec robot_param(std::string name, std::string doc) {
  return ParamSpec::definition(std::move(name), "robots", "robot", std::move(doc));
}

robot::Task task_param(const Params& params, const std::string& name) {
  try {
    return robot::task_from_names(params.strings(name));
  } catch (const Error& e) {
    if (!e.where().parameter.empty()) throw;
    throw params.error(name, e.message(), e.hint());
  }
}

robot::Kinematics make_kinematics(const Params& params, const robot::Robot& robot, const robot::Task& task) {
  try {
    return robot::Kinematics(robot, task);
  } catch (const Error& e) {
    throw params.error("task", e.message(), e.hint());
  }
}

void expect_joint_vector(SizeContext& sizes, int port, const robot::Robot& robot, const std::string& what) {
  const Size q = sizes.input(port);
  if (q.rows == robot.dof() && q.cols == 1) return;
  const std::string n = std::to_string(robot.dof());
  throw sizes.input_error(port, what + " is " + q.str() + " but robot '" + robot.name + "' has " + n +
                                    (robot.dof() == 1 ? " joint" : " joints"),
                          "feed a " + n + "x1 column, one value per joint");
}

ChainBlock::ChainBlock(const Params& params, const robot::Task& task)
    : Block(params),
      model_(cached_robot(params.definition("robot"))),
      kin_(make_kinematics(params, *model_, task)),
      n_(kin_.dof()) {}

void ChainBlock::initialize() {
  chain_ = shared_chain(model_.get(), kin_, in(0).data());
  chain_->invalidate();
}

}  // namespace blockrun::blocks

// Shared support of the robotics blocks: robot models parsed once per robot definition (a small
// process-wide cache), the task parameter, and the q-size check every block makes.
#pragma once

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "blocks/common/elementwise.hpp"
#include "blocks/robotics/robot/kinematics.hpp"
#include "blocks/robotics/robot/robot.hpp"
#include "engine/block.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace blockrun::blocks {

// The diagrams' "robots" (docs/diagram-format.md#5-robots): an entry is a robot object inline, the
// path of a JSON robot file, or the path of a URDF file (read by robot::robot_from_urdf); a
// robot's "urdf" is a path. Every entry is parsed and checked when a diagram compiles (refusals
// name robot, joint and field), whether or not a block uses it. Adds the section unless the
// registry has it already (the robotics and sinks families both need it).
void add_robot_definitions(Registry& registry);

// A block's parameter that names one of the diagram's robots.
ParamSpec robot_param(std::string name, std::string doc);

// The robot of a diagram's robot entry. Parsed by robot::robot_from_json the first time a
// definition is seen and shared afterwards: the cache is keyed by the entry's name, source and
// text, so every block of a compile that names the same robot gets the same robot, and an edited
// file is parsed afresh. Refusals (robot, joint, field) are robot_from_json's.
std::shared_ptr<const robot::Robot> cached_robot(const Definition& definition);

// The block's `task` parameter as a task list; a bad list is refused at the parameter.
robot::Task task_param(const Params& params, const std::string& name = "task");

// Builds Kinematics(robot, task); a refusal (phi on a non-planar arm) is located at `task`.
robot::Kinematics make_kinematics(const Params& params, const robot::Robot& robot, const robot::Task& task);

// Kinematics shared by the blocks of one program that evaluate the same robot, for the same task,
// at the same q (the same output port: the same buffer of the program's arena), so that the chain
// is computed once per step: the first block that runs in a step updates it, the others find q
// unchanged and reuse its frames. Keyed by the model, the task and the q buffer's address, so two
// programs (two arenas) never share one. Obtain it in Block::initialize (buffers are bound by then).
class SharedChain {
 public:
  explicit SharedChain(robot::Kinematics kinematics) : kin_(std::move(kinematics)), last_q_(kin_.dof()) {}
  // Updates the frames at q (n values) unless they are already at this q.
  const robot::Kinematics& at(const double* q) {
    const int n = kin_.dof();
    double* const last = last_q_.data();
    if (valid_ && std::equal(q, q + n, last)) return kin_;
    kin_.update(q);
    copy_elements(q, n, last);
    valid_ = true;
    return kin_;
  }
  void invalidate() { valid_ = false; }

 private:
  robot::Kinematics kin_;
  robot::JointVector last_q_;
  bool valid_ = false;
};

// The object the blocks of one program share under `key` (SharedChain, SharedDynamics): the one
// made for that key while some block still holds it, else a new one from make(). Keys name
// buffers of a program's arena, so two programs never share one; entries no block holds are
// forgotten. One table per type, for the whole process, taken under its lock.
template <class T, class Make>
std::shared_ptr<T> shared_by_key(const std::string& key, Make make) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<T>> entries;
  std::lock_guard<std::mutex> lock(mutex);
  for (auto it = entries.begin(); it != entries.end();) it = it->second.expired() ? entries.erase(it) : std::next(it);
  if (auto found = entries.find(key); found != entries.end())
    if (auto shared = found->second.lock()) return shared;
  std::shared_ptr<T> shared = make();
  entries[key] = shared;
  return shared;
}

// `model` is cached_robot()'s pointer for the robot, `kinematics` the block's own (robot and task).
std::shared_ptr<SharedChain> shared_chain(const robot::Robot* model, const robot::Kinematics& kinematics,
                                          const double* q_buffer);

// The base of the blocks that evaluate a robot's chain at q, their input 0 (DirectKinematics,
// JacobianSubsystem): the robot of parameter `robot`, the block's own Kinematics for its task (its
// refusals come at construction), and from initialize() on the chain it shares with the blocks of
// the same robot, task and q.
class ChainBlock : public Block {
 protected:
  ChainBlock(const Params& params, const robot::Task& task);
  void initialize() override;

  std::shared_ptr<const robot::Robot> model_;
  robot::Kinematics kin_;               // the block's own
  std::shared_ptr<SharedChain> chain_;  // shared with blocks of the same robot, task and q
  int n_;                               // joints
};

// The run-time error of a block whose Euler-angle task reached pitch = +-pi/2.
std::string euler_singularity_message();

// Refuses input `port` unless it is n x 1, n the robot's joint count (`what`: the input's name):
//   "q is 3x1 but robot 'scara' has 4 joints".
void expect_joint_vector(SizeContext& sizes, int port, const robot::Robot& robot, const std::string& what = "q");

}  // namespace blockrun::blocks

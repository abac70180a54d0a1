#include "blocks/robotics/dynamics_support.hpp"

#include "blocks/robotics/robot_cache.hpp"

#include <cstdint>

namespace blockrun::blocks {

std::shared_ptr<const robot::Robot> dynamics_robot(const Params& params, const std::string& name) {
  const Definition& ref = params.definition(name);
  auto model = cached_robot(ref);
  for (const robot::Joint& joint : model->joints)
    if (joint.mass > 0 || !joint.inertia.isZero(0)) return model;
  throw params.error(name,
                     "robot '" + model->name + "' has no inertial parameters: no joint gives its link a mass or an "
                     "inertia, so B(q) would be zero",
                     "give the joints 'mass', 'com' and 'inertia' as docs/diagram-format.md#5-robots describes; "
                     "diagrams/robots/planar2.json is an example");
}

DynamicsBlock::DynamicsBlock(const Params& params)
    : Block(params), robot_(dynamics_robot(params)), dyn_(*robot_), n_(robot_->dof()) {}

SharedDynamics::SharedDynamics(std::shared_ptr<const robot::Robot> model)
    : model_(std::move(model)), dyn_(*model_), n_(model_->dof()), B_(n_, n_), h_(n_), last_(2 * static_cast<std::size_t>(n_)) {}

void SharedDynamics::compute(const double* q, const double* qd) {
  dyn_.inertia_and_effects(q, qd, B_.data(), h_.data());  // B_ is n_ x n_, h_ n_ (the constructor's)
  copy_values(q, n_, last_.data());  // inline: a memmove call costs more than these few values
  copy_values(qd, n_, last_.data() + n_);
  valid_ = true;
  ++computations_;
}

std::shared_ptr<SharedDynamics> shared_dynamics(const std::shared_ptr<const robot::Robot>& model, const double* q_buffer,
                                                const double* qd_buffer) {
  const auto address = [](const void* p) { return std::to_string(reinterpret_cast<std::uintptr_t>(p)); };
  const std::string key = address(model.get()) + "/" + address(q_buffer) + "/" + address(qd_buffer);
  return shared_by_key<SharedDynamics>(key, [&] { return std::make_shared<SharedDynamics>(model); });
}

void DynamicsBlock::share_dynamics() {
  // Called again (without allocating) when an enabled subsystem resets its blocks: the buffers
  // are the same, so is the entry.
  if (!shared_) shared_ = shared_dynamics(robot_, in(0).data(), in(1).data());
  shared_->invalidate();
}

void DynamicsBlock::expect_joint_inputs(SizeContext& sizes, std::initializer_list<const char*> inputs) const {
  int port = 0;
  for (const char* name : inputs) expect_joint_vector(sizes, port++, *robot_, name);
}

}  // namespace blockrun::blocks

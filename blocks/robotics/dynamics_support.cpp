#include "blocks/robotics/dynamics_support.hpp"

#include "blocks/robotics/robot_cache.hpp"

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

void DynamicsBlock::expect_joint_inputs(SizeContext& sizes, std::initializer_list<const char*> inputs) const {
  int port = 0;
  for (const char* name : inputs) expect_joint_vector(sizes, port++, *robot_, name);
}

}  // namespace blockrun::blocks

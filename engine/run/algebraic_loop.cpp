#include "engine/run/algebraic_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace blockrun {

LoopNewton::LoopNewton(Program& program, int position)
    : cut_(static_cast<LoopCut&>(*program.blocks()[position].block)),
      v_(cut_.guesses().data(), static_cast<Eigen::Index>(cut_.guesses().size())),
      where_(program.blocks()[position].where()) {
  for (int b : cut_.loop().blocks) blocks_.push_back(program.blocks()[b].block.get());
  const ProgramBlock& cut_block = program.blocks()[position];
  for (const auto& [src, port] : cut_block.sources) {
    const Block& source = *program.blocks()[src].block;
    fed_by_.emplace_back(BlockAccess::output_data(source, port), BlockAccess::output_elements(source, port));
  }
  const Eigen::Index n = v_.size();
  loop_v_.setZero(n);
  perturbed_.setZero(n);
  residual_.setZero(n);
  step_.setZero(n);
  jacobian_.setZero(n, n);
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
}

void LoopNewton::evaluate(const Step& step, Eigen::VectorXd& values) {
  for (Block* b : blocks_) b->output(step);
  ++evaluations_;
  double* out = values.data();
  for (const auto& [data, count] : fed_by_) out = std::copy(data, data + count, out);
}

void LoopNewton::solve(const Step& step) {
  const Eigen::Index n = v_.size();
  for (int iteration = 0;; ++iteration) {
    evaluate(step, loop_v_);
    residual_ = loop_v_ - v_;
    const double size = residual_.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(size)) fail(step, "the residual is not finite after " + std::to_string(iteration) + " Newton iterations");
    if (size <= 1e-12 * std::max(1.0, v_.lpNorm<Eigen::Infinity>())) return;
    if (iteration == kMaxIterations)
      fail(step, "it did not converge in " + std::to_string(kMaxIterations) + " Newton iterations (|residual| = " +
                     number_text(size) + ")");
    // The Jacobian of loop(v) - v, a column per guess by forward differences.
    for (Eigen::Index j = 0; j < n; ++j) {
      const double kept = v_[j];
      const double h = std::sqrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(kept));
      v_[j] = kept + h;
      evaluate(step, perturbed_);
      v_[j] = kept;
      jacobian_.col(j) = (perturbed_ - loop_v_) / h;
      jacobian_(j, j) -= 1.0;
    }
    lu_.compute(jacobian_);
    step_.noalias() = lu_.solve(residual_);
    if (!step_.allFinite()) fail(step, "its Jacobian is singular after " + std::to_string(iteration) + " Newton iterations");
    v_ -= step_;
  }
}

void LoopNewton::fail(const Step& step, const std::string& why) const {
  throw Error("algebraic loop " + cut_.description() + " failed at step " + std::to_string(step.k) +
                  " (t = " + number_text(step.t) + "): " + why,
              where_,
              "the loop may have no solution near the last one (a loop gain of 1 has none): check its blocks' "
              "parameters, or break it with a UnitDelay",
              Error::Kind::RunFailed);
}

void attach_loop_solvers(Program& program) {
  for (std::size_t i = 0; i < program.blocks().size(); ++i)
    if (auto* cut = dynamic_cast<LoopCut*>(program.blocks()[i].block.get()))
      cut->attach(std::make_unique<LoopNewton>(program, static_cast<int>(i)));
}

}  // namespace blockrun

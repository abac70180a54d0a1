// Embedding blockrun: register block types of our own, load a diagram, run it, read its logs as
// Eigen matrices. Three block types, each one class: Square (no state), ExponentialAverage
// (discrete state) and Lag (continuous state). docs/embedding.md explains each step.
// Usage: embed [DIAGRAM.json] (default: square.json next to this source); prints every row of
// every log: the log's name, t, then the values.
#include <cstdio>
#include <string>

#include "blockrun.hpp"  // installed as include/blockrun/blockrun.hpp; that folder is on the include path

namespace {

using blockrun::BlockInfo;
using blockrun::ParamSpec;
using blockrun::Params;
using blockrun::SizeContext;
using blockrun::Step;

// y = u.^2, element by element, for a signal of any size. Direct feedthrough, no state.
class Square final : public blockrun::Block {
 public:
  static BlockInfo info() {
    return BlockInfo("Square", "embed", "y = u.^2, element by element.")
        .input("in", "u, any size")
        .output("out", "u.^2, the size of u");
  }
  explicit Square(const Params& params) : Block(params) {
    add_input("in", /*feedthrough=*/true);
    add_output("out");
  }
  void infer_sizes(SizeContext& sizes) override { sizes.set_output(0, sizes.input(0)); }
  void output(const Step&) override { out(0) = in(0).array().square().matrix(); }
};

// Discrete state: an exponential moving average, element by element, at the block's sample hits:
//   y_k = x_k,   x_{k+1} = x_k + a (u_k - x_k),   x_0 = initial.
// y_k does not read u_k, so the input is not direct feedthrough. declare_state() makes the engine
// call update() (phase 3) after every block's output() of the step.
class ExponentialAverage final : public blockrun::Block {
 public:
  static BlockInfo info() {
    return BlockInfo("ExponentialAverage", "embed",
                     "Exponential moving average: y_k = x_k, x_{k+1} = x_k + a (u_k - x_k), x_0 = initial.")
        .param(ParamSpec::number("a", 0.5, "the weight of the newest input, 0 < a <= 1"))
        .param(ParamSpec::number("initial", 0, "x_0, every element"))
        .input("in", "u, any size (not direct feedthrough)")
        .output("out", "y_k = x_k, the size of u");
  }
  explicit ExponentialAverage(const Params& params)
      : Block(params), a_(params.number("a")), initial_(params.number("initial")) {
    if (!(a_ > 0 && a_ <= 1))
      throw params.error("a", "is " + blockrun::number_text(a_) + ", outside (0, 1]", "0.1 averages over about 10 hits");
    add_input("in", /*feedthrough=*/false);
    add_output("out");
    declare_state();
  }
  void infer_sizes(SizeContext& sizes) override { sizes.set_output(0, sizes.input(0)); }
  // Before step 0: x_0, and the output it shows.
  void initialize() override {
    x_.setConstant(output_size(0).rows, output_size(0).cols, initial_);
    out(0) = x_;
  }
  void output(const Step&) override { out(0) = x_; }
  void update(const Step&) override { x_ += a_ * (in(0) - x_); }

 private:
  double a_, initial_;
  Eigen::MatrixXd x_;
};

// Continuous state: a first-order lag, element by element, integrated by the diagram's solver:
//   x' = (u - x) / tau,   y = x,   x(t_start) = initial.
// The engine owns the state: the block says its size (continuous_state_size), sets it in
// initialize(), and writes x' into state_derivative() whenever the solver asks (derivatives).
class Lag final : public blockrun::Block {
 public:
  static BlockInfo info() {
    return BlockInfo("Lag", "embed", "First-order lag: x' = (u - x)/tau, y = x, x(t_start) = initial.")
        .param(ParamSpec::number("tau", 1, "the time constant in seconds, > 0"))
        .param(ParamSpec::number("initial", 0, "x(t_start), every element"))
        .input("in", "u, any size (not direct feedthrough)")
        .output("out", "y = x, the size of u");
  }
  explicit Lag(const Params& params) : Block(params), tau_(params.number("tau")), initial_(params.number("initial")) {
    if (!(tau_ > 0))
      throw params.error("tau", "is " + blockrun::number_text(tau_) + ", not > 0", "a time constant in seconds, such as 0.5");
    add_input("in", /*feedthrough=*/false);
    add_output("out");
    declare_continuous_state();
  }
  void infer_sizes(SizeContext& sizes) override { sizes.set_output(0, sizes.input(0)); }
  int continuous_state_size() const override { return static_cast<int>(output_size(0).count()); }
  void initialize() override {
    continuous_state().setConstant(initial_);
    out(0).reshaped() = continuous_state();
  }
  void output(const Step&) override { out(0).reshaped() = continuous_state(); }
  void derivatives(const Step&) override { state_derivative() = (in(0).reshaped() - continuous_state()) / tau_; }

 private:
  double tau_, initial_;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : EMBED_DEFAULT_DIAGRAM;
  try {
    blockrun::Registry registry = blockrun::standard_registry();
    registry.add<Square>();
    registry.add<ExponentialAverage>();
    registry.add<Lag>();
    auto diagram = blockrun::load_diagram(file, registry);
    blockrun::Simulator sim(blockrun::compile(*diagram, registry));
    const blockrun::RunResult result = sim.run();  // no out dir: the logs stay in memory
    if (!result.completed) {
      std::fprintf(stderr, "embed: run failed: %s\n", result.failure ? result.failure->what() : "?");
      return 1;
    }
    for (const std::string& name : sim.logs().names()) {
      const Eigen::MatrixXd rows = sim.log(name);  // rows of [t, values...]
      for (Eigen::Index r = 0; r < rows.rows(); ++r) {
        std::printf("%s t=%g:", name.c_str(), rows(r, 0));
        for (Eigen::Index c = 1; c < rows.cols(); ++c) std::printf(" %.6g", rows(r, c));
        std::printf("\n");
      }
    }
    return 0;
  } catch (const blockrun::Error& e) {
    std::fprintf(stderr, "embed: %s\n", e.what());
    return 2;
  }
}

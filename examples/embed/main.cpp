// Embedding blockrun: load a diagram, register a block type of our own, run, read a log as an
// Eigen matrix. Usage: embed [DIAGRAM.json] (default: square.json next to this source).
#include <cmath>
#include <cstdio>
#include <string>

#include "blockrun.hpp"  // installed as include/blockrun/blockrun.hpp; that folder is on the include path

namespace {

// y = u.^2, element by element, for a signal of any size. Direct feedthrough, no state.
class Square final : public blockrun::Block {
 public:
  static blockrun::BlockInfo info() {
    return blockrun::BlockInfo("Square", "embed", "y = u.^2, element by element.")
        .input("in", "u, any size")
        .output("out", "u.^2, the size of u");
  }
  explicit Square(const blockrun::Params& params) : Block(params) {
    add_input("in", true);
    add_output("out");
  }
  void infer_sizes(blockrun::SizeContext& sizes) override { sizes.set_output(0, sizes.input(0)); }
  void output(const blockrun::Step&) override { out(0) = in(0).array().square().matrix(); }
};

}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : EMBED_DEFAULT_DIAGRAM;
  try {
    blockrun::Registry registry = blockrun::standard_registry();
    registry.add<Square>();
    auto diagram = blockrun::load_diagram(file, registry);
    blockrun::Simulator sim(blockrun::compile(*diagram, registry));
    const blockrun::RunResult result = sim.run();
    if (!result.completed) {
      std::fprintf(stderr, "embed: run failed: %s\n", result.failure ? result.failure->what() : "?");
      return 1;
    }
    const Eigen::MatrixXd y = sim.log("y");  // rows of [t, y_1, y_2]
    const long last = y.rows() - 1;
    const double t = y(last, 0);
    std::printf("embed: %ld rows; at t = %g: y = [%g, %g]\n", static_cast<long>(y.rows()), t, y(last, 1), y(last, 2));
    // u = [t, -2t], so y = [t^2, 4t^2]: at t = 2, [4, 16].
    const bool ok = y.rows() == 21 && t == 2.0 && std::abs(y(last, 1) - 4.0) < 1e-12 &&
                    std::abs(y(last, 2) - 16.0) < 1e-12 && std::abs(y(5, 2) - 4 * y(5, 0) * y(5, 0)) < 1e-12;
    if (!ok) {
      std::fprintf(stderr, "embed: unexpected values\n");
      return 1;
    }
    std::printf("embed: ok\n");
    return 0;
  } catch (const blockrun::Error& e) {
    std::fprintf(stderr, "embed: %s\n", e.what());
    return 2;
  }
}

// simulation.seed (docs/diagram-format.md#1-a-diagram-file): a whole number >= 0, default 0, refused otherwise with where it is
// written; CompileOptions::seed (blockrun --seed) replaces it; the blocks receive it in RunSetup.
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// A block that keeps the seed its RunSetup carries.
std::uint64_t seen_seed = 12345;
class SeedProbe final : public Block {
 public:
  static BlockInfo info() { return BlockInfo("SeedProbe", "test", "Records RunSetup::seed.").output("out", "0"); }
  explicit SeedProbe(const Params& params) : Block(params) { add_output("out"); }
  void infer_sizes(SizeContext& sizes) override { sizes.set_output(0, {1, 1}); }
  void start(RunSetup& setup) override { seen_seed = setup.seed; }
};

const Registry& seed_probe_registry() {
  static Registry registry = [] {
    Registry r = standard_registry();
    r.add<SeedProbe>();
    return r;
  }();
  return registry;
}

std::string with_seed(const std::string& seed) {
  return diagram(R"({"name": "p", "type": "SeedProbe"})", "",
                 seed.empty() ? R"({"dt": 0.1, "t_final": 0.2})" : R"({"dt": 0.1, "t_final": 0.2, "seed": )" + seed + "}");
}

std::uint64_t seed_of_run(const std::string& text, const CompileOptions& options = {}) {
  seen_seed = 12345;
  Simulator sim(compile_text(text, options, "test.json", seed_probe_registry()));
  EXPECT_TRUE(sim.run().completed);
  return seen_seed;
}

TEST(Seed, DefaultsToZeroAndReachesTheBlocks) {
  EXPECT_EQ(seed_of_run(with_seed("")), 0u);
  EXPECT_EQ(seed_of_run(with_seed("42")), 42u);
  EXPECT_EQ(seed_of_run(with_seed("3.0")), 3u);  // a whole number written as a float
  EXPECT_EQ(seed_of_run(with_seed("18446744073709551615")), 18446744073709551615ULL);  // 2^64 - 1
  EXPECT_EQ(compile_text(with_seed("7"), {}, "test.json", seed_probe_registry()).seed(), 7u);
}

TEST(Seed, TheCompileOptionReplacesTheDiagramsSeed) {
  CompileOptions options;
  options.seed = 9;
  EXPECT_EQ(seed_of_run(with_seed("42"), options), 9u);
  EXPECT_EQ(seed_of_run(with_seed(""), options), 9u);
  options.seed = 0;
  EXPECT_EQ(seed_of_run(with_seed("42"), options), 0u);
}

TEST(Seed, NegativeFractionalOrNonNumericSeedsAreRefusedWhereTheyAreWritten) {
  for (const char* bad : {"-1", "2.5", "\"3\"", "true", "1e30", "-0.5"}) {
    SCOPED_TRACE(bad);
    const Error e = expect_error([&] { load_diagram_text(with_seed(bad), "test.json", seed_probe_registry()); });
    EXPECT_EQ(e.where().file, "test.json");
    EXPECT_GT(e.where().line, 0);
    EXPECT_NE(e.message().find("simulation.seed must be a whole number >= 0"), std::string::npos) << e.message();
    if (std::string(bad) != "1e30")
      EXPECT_NE(e.message().find(std::string("found ") + bad), std::string::npos) << e.message();
    EXPECT_NE(e.hint().find("--seed"), std::string::npos);
  }
}

}  // namespace
}  // namespace blockrun::testing

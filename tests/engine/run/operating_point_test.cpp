// Operating points (docs/diagram-format.md#operating-points): a run saved at T and restarted from
// op.json equals the uninterrupted run from T on (bit for bit under discrete and fixed-step
// solvers, to the tolerance under ode45); the refusals of a bad op.json; every stateful block of
// the standard registry saves and restores its state.
#include "engine/testing/block_harness.hpp"
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << "expected '" << (part) << "' in:\n" << (text)

const std::string kDiscrete = diagram(
    R"({"name": "u", "type": "Sine", "params": {"frequency": 3}},
       {"name": "s", "type": "Sum", "params": {"signs": "+-"}},
       {"name": "d", "type": "UnitDelay", "params": {"initial": 0.25}},
       {"name": "f", "type": "DiscreteTransferFunction", "params": {"numerator": [0.5, -0.45], "denominator": [1, -1]}},
       {"name": "i", "type": "DiscreteIntegrator", "params": {"initial": 1}},
       {"name": "log_i", "type": "ToWorkspace"}, {"name": "log_f", "type": "ToWorkspace"})",
    R"({"from": "u", "to": "s.in1"}, {"from": "d", "to": "s.in2"}, {"from": "s", "to": "f"}, {"from": "f", "to": ["i", "log_f"]},
       {"from": "i", "to": ["d", "log_i"]})",
    R"({"dt": 0.1, "t_final": 3})");

std::string continuous(const std::string& solver, const std::string& tolerances = "") {
  return diagram(
      R"({"name": "u", "type": "Sine", "params": {"frequency": 2}},
         {"name": "osc", "type": "StateSpace", "params": {"A": [[0, 1], [-4, -0.3]], "B": [[0], [1]], "C": [[1, 0]], "D": [[0]],
                                                          "initial": [[1], [0]]}},
         {"name": "x", "type": "Integrator", "params": {"initial": 0.5}},
         {"name": "d", "type": "UnitDelay"},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "u", "to": "osc"}, {"from": "osc", "to": ["x", "d"]}, {"from": "x", "to": "log"})",
      R"({"dt": 0.05, "t_final": 2, "solver": ")" + solver + "\"" + tolerances + "}");
}

struct Restart {
  Eigen::MatrixXd whole;      // the uninterrupted run's log from step k0 on
  Eigen::MatrixXd restarted;  // the run from op.json
  std::string op_text;
};

// Runs `json` whole, saving at step k0 into op.json, then again from that file.
Restart save_and_restart(const std::string& json, long k0, const std::string& log) {
  TempDir dir;
  Simulator whole(compile_text(json));
  RunOptions saving;
  std::optional<fs::path> file;
  saving.save_at = RunOptions::SaveAt{k0, [&](const OperatingPoint& op) { file = write_op_file(dir.path(), whole, op); }};
  const RunResult r = whole.run(saving);
  EXPECT_TRUE(r.completed);
  EXPECT_TRUE(file.has_value());
  Restart out;
  if (!file) return out;
  out.op_text = read_text(*file);
  Simulator again(compile_text(json));
  RunOptions from;
  from.start = read_op_file(file->string(), again);
  const RunResult r2 = again.run(from);
  EXPECT_TRUE(r2.completed);
  EXPECT_EQ(r2.first_step, k0);
  EXPECT_EQ(r2.steps_run, again.program().steps() + 1 - k0);
  const Eigen::MatrixXd all = whole.log(log);
  out.whole = all.bottomRows(all.rows() - k0);
  out.restarted = again.log(log);
  return out;
}

TEST(OperatingPoint, ADiscreteRunRestartedFromOpJsonEqualsTheUninterruptedOneBitForBit) {
  const Restart r = save_and_restart(kDiscrete, 13, "log_i");
  ASSERT_EQ(r.restarted.rows(), 31 - 13);
  EXPECT_EQ(r.restarted(0, 0), 0.1 * 13);
  for (Eigen::Index i = 0; i < r.whole.size(); ++i) EXPECT_EQ(r.restarted.data()[i], r.whole.data()[i]) << i;
  const Restart f = save_and_restart(kDiscrete, 13, "log_f");
  for (Eigen::Index i = 0; i < f.whole.size(); ++i) EXPECT_EQ(f.restarted.data()[i], f.whole.data()[i]) << i;
  EXPECT_HAS(r.op_text, "\"blockrun_op\": 1");
  EXPECT_HAS(r.op_text, "\"t\": 1.3");
  EXPECT_HAS(r.op_text, "\"d\": [");
  EXPECT_HAS(r.op_text, "\"f\": [");
  EXPECT_HAS(r.op_text, "\"i\": [");
  EXPECT_EQ(r.op_text.find("\"log_i\""), std::string::npos);  // a sink has no state
}

TEST(OperatingPoint, SavedAtStepZeroIsTheInitialState) {
  const Restart r = save_and_restart(kDiscrete, 0, "log_i");
  ASSERT_EQ(r.restarted.rows(), 31);
  for (Eigen::Index i = 0; i < r.whole.size(); ++i) EXPECT_EQ(r.restarted.data()[i], r.whole.data()[i]) << i;
  EXPECT_HAS(r.op_text, "\"d\": [0.25]");
}

TEST(OperatingPoint, AFixedStepContinuousRunRestartsBitForBit) {
  for (const char* solver : {"ode4", "ode1", "ode2"}) {
    const Restart r = save_and_restart(continuous(solver), 17, "log");
    ASSERT_EQ(r.restarted.rows(), 41 - 17) << solver;
    for (Eigen::Index i = 0; i < r.whole.size(); ++i) EXPECT_EQ(r.restarted.data()[i], r.whole.data()[i]) << solver << " " << i;
    EXPECT_HAS(r.op_text, "\"osc\": [");
  }
}

TEST(OperatingPoint, AnOde45RunRestartsToTheSolversTolerance) {
  const Restart r = save_and_restart(continuous("ode45", R"(, "rtol": 1e-10, "atol": 1e-12)"), 17, "log");
  ASSERT_EQ(r.restarted.rows(), r.whole.rows());
  EXPECT_EQ(r.restarted.col(0), r.whole.col(0));  // the same grid times
  EXPECT_LE((r.restarted - r.whole).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(OperatingPoint, OpJsonRoundTripsEveryDoubleExactly) {
  Simulator sim(compile_text(kDiscrete));
  sim.begin();
  sim.advance_to(6);
  const OperatingPoint op = sim.operating_point();
  sim.end();
  EXPECT_EQ(op.step, 7);
  TempDir dir;
  const fs::path file = write_op_file(dir.path(), sim, op);
  const OperatingPoint back = read_op_file(file.string(), sim);
  EXPECT_EQ(back.step, 7);
  ASSERT_EQ(back.states.size(), op.states.size());
  for (std::size_t b = 0; b < op.states.size(); ++b) EXPECT_EQ(back.states[b], op.states[b]) << b;  // bit for bit
}

// An op.json for kDiscrete with `states` as given (t = 1.3 unless `t` is given).
Error refusal_of(const std::string& states, const std::string& t = "1.3", const std::string& extra = "") {
  TempDir dir;
  const fs::path file = dir.write("op.json", "{\"blockrun_op\": 1, \"t\": " + t + ",\n \"states\": {\n" + states + "}" + extra + "}");
  Simulator sim(compile_text(kDiscrete));
  try {
    read_op_file(file.string(), sim);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "not refused: " << states;
  return Error("");
}

TEST(OperatingPoint, AnUnknownBlockIsRefusedWithFileLineAndTheNearName) {
  const Error e = refusal_of("  \"dd\": [1]\n");
  EXPECT_HAS(e.message(), "no block 'dd'");
  EXPECT_EQ(e.where().line, 3);
  EXPECT_HAS(e.where().str(), "op.json:3:");
  EXPECT_HAS(e.hint(), "'d'");
  EXPECT_EQ(e.kind(), Error::Kind::Refused);
}

TEST(OperatingPoint, AWrongSizeIsRefusedWithBothCounts) {
  const Error e = refusal_of("  \"i\": [1],\n  \"d\": [1, 2]\n");
  EXPECT_HAS(e.message(), "the state of 'd' (UnitDelay) has 2 values, but the block's is 1");
  EXPECT_EQ(e.where().line, 4);
}

TEST(OperatingPoint, ABlockWithoutStateAndANonNumberAreRefused) {
  EXPECT_HAS(refusal_of("  \"s\": [1]\n").message(), "'s' (Sum) has no state");
  EXPECT_HAS(refusal_of("  \"d\": [\"x\"]\n").message(), "value 1 of the state of 'd' is \"x\", not a number");
  EXPECT_HAS(refusal_of("  \"d\": 1\n").message(), "not an array of numbers");
}

TEST(OperatingPoint, ATimeThatIsNoGridTimeIsRefusedNamingTheNearestOnes) {
  const Error e = refusal_of("", "1.33");
  EXPECT_HAS(e.message(), "t = 1.33 is not a grid time");
  EXPECT_HAS(e.hint(), "1.3 and 1.4");
  EXPECT_EQ(e.where().line, 1);
  EXPECT_HAS(refusal_of("", "7").message(), "outside the run's times 0 .. 3");
}

TEST(OperatingPoint, AMalformedFileIsRefused) {
  EXPECT_HAS(refusal_of("", "1.3", ", \"extra\": 1").message(), "unknown key 'extra'");
  TempDir dir;
  Simulator sim(compile_text(kDiscrete));
  const fs::path broken = dir.write("op.json", "{\"blockrun_op\": 1, \"t\": ");
  EXPECT_THROW(read_op_file(broken.string(), sim), Error);
  const fs::path no_version = dir.write("v.json", "{\"t\": 0, \"states\": {}}");
  try {
    read_op_file(no_version.string(), sim);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_HAS(e.message(), "no \"blockrun_op\"");
  }
}

TEST(OperatingPoint, ABlockMissingFromTheFileKeepsItsInitialState) {
  Simulator sim(compile_text(kDiscrete));
  TempDir dir;
  const fs::path file = dir.write("op.json", R"({"blockrun_op": 1, "t": 0.5, "states": {"d": [7]}})");
  RunOptions from;
  from.start = read_op_file(file.string(), sim);
  sim.run(from);
  const Eigen::MatrixXd i = sim.log("log_i");
  EXPECT_EQ(i(0, 0), 0.5);
  EXPECT_EQ(i(0, 1), 1.0);  // DiscreteIntegrator's initial
}

TEST(OperatingPoint, AStepWhereASlowBlockHoldsAnOutputIsRefusedNamingTimesThatWork) {
  Simulator sim(compile_text(diagram(
      R"({"name": "u", "type": "Sine"}, {"name": "g", "type": "ZeroOrderHold", "sample_time": 0.2},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "u", "to": "g"}, {"from": "g", "to": "log"})")));
  try {
    sim.check_restart_step(3, Where{});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_HAS(e.message(), "'g' (ZeroOrderHold, every 2 steps) does not hit there");
    EXPECT_HAS(e.hint(), "t = 0.2 or 0.4");
  }
  EXPECT_NO_THROW(sim.check_restart_step(4, Where{}));
}

// Every block of the standard registry that declares state: constructed with its defaults (and
// 1x1 inputs), run a few steps, saved, then a fresh one restored goes on with the same outputs.
TEST(OperatingPoint, EveryStatefulBlockOfTheRegistrySavesAndRestoresItsState) {
  const Registry registry = standard_registry();
  int checked = 0;
  std::vector<std::string> stateful;
  for (const BlockInfo& info : registry.all()) {
    if (!info.make) continue;  // structure: made by the engine
    std::unique_ptr<BlockHarness> a;
    int inputs = 0;
    for (; inputs <= 3 && !a; ++inputs) {
      try {
        a = std::make_unique<BlockHarness>(registry, info.type, Json::object(), std::vector<Size>(inputs, Size{1, 1}), 0.1);
      } catch (const std::exception&) {  // needs parameters or other inputs: not constructible by default
      }
    }
    if (!a || !a->block().has_state()) continue;
    --inputs;
    stateful.push_back(info.type);
    // ZeroOrderHold declares state for its rate alone: it keeps nothing between hits.
    if (info.type == "ZeroOrderHold") continue;
    EXPECT_GT(a->block().discrete_state_size(), 0) << info.type << " declares state but saves none";
    const auto drive = [&](BlockHarness& h, long k) {
      for (int i = 0; i < inputs; ++i) h.set_input(i, Eigen::MatrixXd::Constant(1, 1, std::sin(1.7 * k + i) + (k % 3 == 0 ? 2 : -1)));
    };
    for (long k = 0; k < 5; ++k) {
      drive(*a, k);
      a->step();
    }
    std::vector<double> saved(static_cast<std::size_t>(a->block().discrete_state_size()));
    a->block().save_state(saved.data());
    BlockHarness b(registry, info.type, Json::object(), std::vector<Size>(inputs, Size{1, 1}), 0.1);
    ASSERT_EQ(b.block().discrete_state_size(), static_cast<int>(saved.size())) << info.type;
    b.block().restore_state(saved.data());
    std::vector<double> again(saved.size());
    b.block().save_state(again.data());
    EXPECT_EQ(again, saved) << info.type;
    for (long k = 5; k < 12; ++k) {
      drive(*a, k);
      drive(b, k);
      const Eigen::MatrixXd ya = a->step(), yb = b.step();
      if (a->block().output_count() > 0) EXPECT_EQ(ya, yb) << info.type << " at k = " << k;
    }
    ++checked;
  }
  EXPECT_GE(checked, 10) << "stateful blocks found: " << join(stateful);
}

}  // namespace
}  // namespace blockrun::testing

// The step loop allocates nothing after the first step (architecture: everything is sized before
// the run). operator new / delete and (on glibc without sanitizers, since Eigen allocates with
// malloc) malloc itself are counted for the whole engine_tests program by
// tests/support/allocation_counter.hpp, included here once; the count only ever goes up, so other
// tests are not disturbed.
#include "tests/engine/engine_helpers.hpp"
// engine_tests also counts the std::align_val_t forms of operator new.
#define BLOCKRUN_ALLOCATION_COUNTER_ALIGNED_NEW
#include "tests/support/allocation_counter.hpp"

namespace blockrun::testing {
namespace {

TEST(Allocation, CountersSeeAllocations) {
  BLOCKRUN_SKIP_UNLESS_COUNTING_NEW();
  const long before = allocation_counter::total();
  auto* p = new std::vector<double>(100);
  delete p;
  EXPECT_GE(allocation_counter::total() - before, 2);
#if BLOCKRUN_COUNTS_MALLOC
  const long m = allocation_counter::total();
  Eigen::MatrixXd big(50, 50);  // Eigen allocates with malloc
  big.setZero();
  EXPECT_GE(allocation_counter::total() - m, 1);
#endif
}

// FromWorkspace -> Product(matrix "/*", inv(A)*u) -> Gain -> Sum <- UnitDelay; Sum ->
// DiscreteIntegrator -> ToWorkspace; the matrix A logged too (row by row).
std::string busy_diagram(bool multirate) {
  return diagram(
      std::string(R"(
    {"name": "u", "type": "FromWorkspace", "params": {"time": [0, 0.5, 1], "data": [[1, 0], [2, 1], [0, 3]]}},
    {"name": "A", "type": "Constant", "params": {"value": [[2, 1], [1, 3]]}},
    {"name": "solve", "type": "Product", "params": {"ops": "/*", "multiplication": "matrix"}},
    {"name": "g", "type": "Gain", "params": {"gain": 0.5}},
    {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
    {"name": "d", "type": "UnitDelay", "params": {"initial": [0, 0]})") +
          (multirate ? R"(, "sample_time": [0.003, 0.001])" : "") + R"(},
    {"name": "i", "type": "DiscreteIntegrator", "params": {"initial": [0, 0], "upper": 10})" +
          (multirate ? R"(, "sample_time": 0.002)" : "") + R"(},
    {"name": "ilog", "type": "ToWorkspace"},
    {"name": "Alog", "type": "ToWorkspace", "params": {"decimation": 3}})",
      R"({"from": "u", "to": "solve.in2"}, {"from": "A", "to": ["solve.in1", "Alog"]}, {"from": "solve", "to": "g"},
         {"from": "g", "to": "e.in1"}, {"from": "d", "to": "e.in2"}, {"from": "e", "to": ["d", "i"]},
         {"from": "i", "to": "ilog"})",
      R"({"dt": 0.001, "t_final": 1})");
}

struct Counts {
  long at_first = -1;  // at the first progress call with k >= 1
  long at_last = -1;   // at k == N
  long first_k = -1;
};

Counts run_counting(Simulator& sim, RunOptions options) {
  static Counts counts;  // the callback touches only this: no capture, no allocation
  counts = Counts{};
  options.progress = [](long k, long n) {
    if (k >= 1 && counts.at_first < 0) {
      counts.at_first = allocation_counter::total();
      counts.first_k = k;
    }
    if (k == n) counts.at_last = allocation_counter::total();
  };
  const RunResult r = sim.run(options);
  EXPECT_TRUE(r.completed);
  return counts;
}

void expect_no_allocation(bool multirate, bool to_file) {
  SCOPED_TRACE(std::string(multirate ? "multi-rate" : "base rate") + (to_file ? ", with an out dir" : ", in memory"));
  Simulator sim(compile_text(busy_diagram(multirate)));
  TempDir dir;
  RunOptions options;
  if (to_file) options.out_dir = dir.path();
  const Counts c = run_counting(sim, options);
  ASSERT_GE(c.at_first, 0) << "progress was never called with k >= 1";
  ASSERT_GE(c.at_last, 0) << "progress was never called with k == N";
  EXPECT_LE(c.first_k, 10);
  EXPECT_EQ(c.at_last - c.at_first, 0) << "allocations between step " << c.first_k << " and the last step";
  // The run computed something: the integrator moved and the logs have every row.
  const Eigen::MatrixXd m = sim.log("ilog");
  EXPECT_EQ(m.rows(), 1001);
  EXPECT_GT(m(1000, 1), 0.0);
  EXPECT_EQ(sim.log("Alog").rows(), 334);
  // A second run of the same Simulator is as quiet.
  const Counts again = run_counting(sim, options);
  EXPECT_EQ(again.at_last - again.at_first, 0);
}

// A continuous plant (StateSpace and an Integrator with limits) fed by a FromWorkspace and a
// digital Gain, with each solver.
void expect_no_allocation_continuous(const std::string& solver) {
  SCOPED_TRACE(solver);
  Simulator sim(compile_text(diagram(
      R"({"name": "u", "type": "FromWorkspace", "params": {"time": [0, 0.5, 1], "data": [[1], [2], [0]]}},
         {"name": "k", "type": "Gain", "params": {"gain": 2}, "sample_time": 0.002},
         {"name": "ss", "type": "StateSpace", "params": {"A": [[0, 1], [-4, -1]], "B": [[0], [1]], "C": [[1, 0]]}},
         {"name": "x", "type": "Integrator", "params": {"upper": 0.1}},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "u", "to": "k"}, {"from": "k", "to": "ss"}, {"from": "ss", "to": "x"}, {"from": "x", "to": "log"})",
      R"({"dt": 0.001, "t_final": 1, "solver": ")" + solver + "\"}")));
  const Counts c = run_counting(sim, {});
  ASSERT_GE(c.at_first, 0);
  EXPECT_EQ(c.at_last - c.at_first, 0) << "allocations between step " << c.first_k << " and the last step";
  EXPECT_GT(sim.log("log")(1000, 1), 0.0);
  const Counts again = run_counting(sim, {});
  EXPECT_EQ(again.at_last - again.at_first, 0);
}

TEST(Allocation, NoneInTheStepLoopWithEachSolver) {
  for (const char* solver : {"ode1", "ode2", "ode4", "ode45", "cvode"}) expect_no_allocation_continuous(solver);
}

TEST(Allocation, NoneInTheStepLoopInMemory) { expect_no_allocation(false, false); }
TEST(Allocation, NoneInTheStepLoopWithOutDir) { expect_no_allocation(false, true); }
TEST(Allocation, NoneInTheStepLoopMultiRateInMemory) { expect_no_allocation(true, false); }
TEST(Allocation, NoneInTheStepLoopMultiRateWithOutDir) { expect_no_allocation(true, true); }

}  // namespace
}  // namespace blockrun::testing

namespace blockrun::testing {
namespace {

// The discrete blocks in a whole run: noise into a discrete PI loop around a discrete plant
// (DiscreteStateSpace), a transfer-function filter, a zero-order hold at 5 ms, with logs.
TEST(Allocation, NoneInTheStepLoopWithTheDiscreteBlocksAndRandomSources) {
  const std::string text = diagram(R"(
    {"name": "ref", "type": "UniformRandomNumber", "params": {"min": -1, "max": 1}, "sample_time": 0.005},
    {"name": "noise", "type": "RandomNumber", "params": {"std": 0.01}},
    {"name": "e", "type": "Sum", "params": {"signs": "+-+"}},
    {"name": "pi", "type": "DiscreteTransferFunction", "params": {"numerator": [0.5, -0.45], "denominator": [1, -1]}},
    {"name": "plant", "type": "DiscreteStateSpace",
     "params": {"A": [[1, 0.001], [0, 0.99]], "B": [0, 0.001], "C": [[1, 0]]}},
    {"name": "zoh", "type": "ZeroOrderHold", "sample_time": 0.005},
    {"name": "log", "type": "ToWorkspace"})",
                                   R"({"from": "ref", "to": "e.in1"}, {"from": "zoh", "to": "e.in2"}, {"from": "noise", "to": "e.in3"},
       {"from": "e", "to": "pi"}, {"from": "pi", "to": "plant"}, {"from": "plant", "to": ["zoh", "log"]})",
                                   R"({"dt": 0.001, "t_final": 1, "seed": 3})");
  Simulator sim(compile_text(text));
  for (bool to_file : {false, true}) {
    SCOPED_TRACE(to_file ? "with an out dir" : "in memory");
    TempDir dir;
    RunOptions options;
    if (to_file) options.out_dir = dir.path();
    const Counts c = run_counting(sim, options);
    ASSERT_GE(c.at_first, 0);
    ASSERT_GE(c.at_last, 0);
    EXPECT_EQ(c.at_last - c.at_first, 0) << "allocations between step " << c.first_k << " and the last step";
    const Eigen::MatrixXd m = sim.log("log");
    EXPECT_EQ(m.rows(), 1001);
    EXPECT_NE(m(1000, 1), 0.0);
  }
}

}  // namespace
}  // namespace blockrun::testing

namespace blockrun::testing {
namespace {

// An enabled subsystem switched on and off every 50 ms (with on_enable "reset" its
// blocks are initialised again at each enabling) around the stateful blocks, the continuous PID
// and TransportDelay, an Integrator with a limit and a sink inside, with each solver.
std::string enabled_allocation_diagram(const std::string& solver, const std::string& on_enable) {
  return diagram(R"(
    {"name": "pulse", "type": "PulseGenerator", "params": {"period": 0.1}},
    {"name": "u", "type": "Sine", "params": {"frequency": 7}},
    {"name": "sub", "type": "Subsystem", "params": {"enable": true, "on_enable": ")" + on_enable + R"(", "diagram": {
      "blocks": [
        {"name": "u", "type": "Inport"},
        {"name": "ud", "type": "UnitDelay"},
        {"name": "di", "type": "DiscreteIntegrator", "params": {"initial": 0.5, "upper": 2}},
        {"name": "dl", "type": "Delay", "params": {"length": 3, "initial": 1}},
        {"name": "td", "type": "TransportDelay", "params": {"delay": 0.0025, "initial": 2}},
        {"name": "pid", "type": "PID", "params": {"P": 1, "I": 2, "D": 0.1, "upper": 1, "initial": 0.2}},
        {"name": "x", "type": "Integrator", "params": {"initial": 0.1, "upper": 5}},
        {"name": "rl", "type": "RateLimiter", "params": {"initial": 0.3}},
        {"name": "relay", "type": "Relay", "params": {"on_point": 0.2, "off_point": 0.1, "initial": "on"}},
        {"name": "dss", "type": "DiscreteStateSpace", "params": {"A": [[0.9]], "B": [1], "C": [[1]], "initial": [1]}},
        {"name": "dtf", "type": "DiscreteTransferFunction", "params": {"numerator": [0.5], "denominator": [1, -0.5]}},
        {"name": "dd", "type": "DiscreteDerivative"},
        {"name": "noise", "type": "RandomNumber"},
        {"name": "inner", "type": "ToWorkspace"},
        {"name": "y", "type": "Outport"}
      ],
      "links": [{"from": "u", "to": "ud"}, {"from": "ud", "to": "di"}, {"from": "di", "to": "dl"}, {"from": "dl", "to": "td"},
                {"from": "td", "to": "pid"}, {"from": "pid", "to": "x"}, {"from": "x", "to": "rl"}, {"from": "rl", "to": "relay"},
                {"from": "relay", "to": "dss"}, {"from": "dss", "to": "dtf"}, {"from": "dtf", "to": "dd"}, {"from": "dd", "to": "y"},
                {"from": "noise", "to": "inner"}]}}},
    {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "pulse", "to": "sub.enable"}, {"from": "u", "to": "sub.u"}, {"from": "sub", "to": "log"})",
                 R"({"dt": 0.001, "t_final": 1, "solver": ")" + solver + "\"}");
}

TEST(Allocation, NoneInTheStepLoopWithAnEnabledSubsystemSwitchedOnAndOff) {
  for (const char* solver : {"ode4", "ode45", "cvode"}) {
    for (const char* mode : {"held", "reset"}) {
      SCOPED_TRACE(std::string(solver) + ", " + mode);
      Simulator sim(compile_text(enabled_allocation_diagram(solver, mode)));
      EXPECT_TRUE(sim.program().find("sub/pid")->continuous_rate);
      EXPECT_TRUE(sim.program().find("sub/td")->continuous_rate);
      for (int run = 0; run < 2; ++run) {
        const Counts c = run_counting(sim, {});
        ASSERT_GE(c.at_first, 0);
        ASSERT_GE(c.at_last, 0);
        EXPECT_EQ(c.at_last - c.at_first, 0) << "allocations between step " << c.first_k << " and the last step";
      }
      EXPECT_EQ(sim.log("log").rows(), 1001);
      const Eigen::Index inner = sim.log("sub.inner").rows();  // enabled about half the time
      EXPECT_GT(inner, 450);
      EXPECT_LT(inner, 550);
    }
  }
}

}  // namespace
}  // namespace blockrun::testing

namespace blockrun::testing {
namespace {

// Events (docs/diagram-format.md#events): the bouncing ball's twelve located impacts, each a
// reset at t* with its event pass and a solver restart, and the time events of a pulse.
TEST(Allocation, NoneInTheStepLoopAtLocatedEvents) {
  const fs::path ball = fs::path(BLOCKRUN_SOURCE_DIR) / "diagrams" / "hybrid" / "bouncing_ball.json";
  Simulator sim(compile_text(read_text(ball), {}, ball.string()));
  const Counts c = run_counting(sim, {});
  ASSERT_GE(c.at_first, 0);
  EXPECT_EQ(c.at_last - c.at_first, 0) << "allocations between step " << c.first_k << " and the last step";
  const Counts again = run_counting(sim, {});
  EXPECT_EQ(again.at_last - again.at_first, 0);
  EXPECT_GE(sim.run().events.size(), 12u);
}

}  // namespace
}  // namespace blockrun::testing

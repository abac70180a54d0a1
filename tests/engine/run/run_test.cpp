// The run (docs/diagram-format.md#1-a-diagram-file and #3-time-and-execution-order, #6-running-blockrun): N = round((t_final - t_start)/dt), t_k = t_start + k*dt from k, N+1
// rows, the last step without an update; --set and --t-final.
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

// A test block that counts the phases it is run in, and has a forward-Euler state x += u*T.
class Probe final : public Block {
 public:
  static BlockInfo info() {
    return BlockInfo("Probe", "test", "Counts its phases; x_{k+1} = x_k + T*u_k, y_k = x_k.")
        .input("in", "u")
        .output("out", "x");
  }
  explicit Probe(const Params& p) : Block(p) {
    add_input("in", false);
    add_output("out");  // phase 1 runs only on blocks with outputs
    declare_state();
    declare_sink();
  }
  void infer_sizes(SizeContext& s) override {
    s.expect_input(0, {1, 1});
    s.set_output(0, {1, 1});
  }
  void initialize() override {
    x = 0;
    outputs = records = updates = 0;
    last_update_k = -1;
  }
  void output(const Step&) override {
    ++outputs;
    out(0)(0, 0) = x;
  }
  void record(const Step& s) override {
    ++records;
    times.push_back(s.t);
  }
  void update(const Step& s) override {
    ++updates;
    last_update_k = s.k;
    x += period() * in(0)(0, 0);
  }
  double x = 0;
  long outputs = 0, records = 0, updates = 0, last_update_k = -1;
  std::vector<double> times;
};

const Registry& probe_registry() {
  static const Registry r = [] {
    Registry reg = standard_registry();
    reg.add<Probe>();
    return reg;
  }();
  return r;
}

std::string clock_log(const std::string& simulation) {
  return diagram(R"({"name": "clk", "type": "Clock"}, {"name": "log", "type": "ToWorkspace"})",
                 R"({"from": "clk", "to": "log"})", simulation);
}

TEST(Run, StepsAndTimesAreComputedFromK) {
  Simulator sim(compile_text(clock_log(R"({"dt": 0.1, "t_final": 0.3})")));
  EXPECT_EQ(sim.program().steps(), 3);
  const RunResult r = sim.run();
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(r.steps_run, 4);
  const Eigen::MatrixXd m = sim.log("log");
  ASSERT_EQ(m.rows(), 4);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(m(k, 0), 0.1 * k) << "k = " << k;  // 3*0.1 = 0.30000000000000004, bit for bit
    EXPECT_EQ(m(k, 1), 0.1 * k) << "k = " << k;  // the Clock outputs t_k
  }
}

TEST(Run, TimesAreNotAccumulated) {
  // t_start = 0.2, dt = 0.1, t_final = 1.2: (1.2 - 0.2)/0.1 = 10.000000000000002, N = 10.
  Simulator sim(compile_text(clock_log(R"({"dt": 0.1, "t_start": 0.2, "t_final": 1.2})")));
  EXPECT_EQ(sim.program().steps(), 10);
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd m = sim.log("log");
  ASSERT_EQ(m.rows(), 11);
  double summed = 0.2;
  bool differs = false;
  for (int k = 0; k <= 10; ++k) {
    EXPECT_EQ(m(k, 0), 0.2 + k * 0.1) << "k = " << k;
    EXPECT_EQ(sim.program().time(k), 0.2 + k * 0.1);
    differs = differs || summed != 0.2 + k * 0.1;
    summed += 0.1;
  }
  EXPECT_TRUE(differs) << "the test should pick times where adding dt up drifts";
}

TEST(Run, StepCountRoundsHalvesAwayFromZero) {
  // 0.625 / 0.25 = 2.5 exactly: N = 3 (not 2, as round-half-even would give).
  EXPECT_EQ(compile_text(clock_log(R"({"dt": 0.25, "t_final": 0.625})")).steps(), 3);
  // 0.3 / 0.1 = 2.9999999999999996: N = 3 (not truncated to 2).
  EXPECT_EQ(compile_text(clock_log(R"({"dt": 0.1, "t_final": 0.3})")).steps(), 3);
  // t_final == t_start: one step, k = 0.
  Simulator sim(compile_text(clock_log(R"({"dt": 0.1, "t_start": 1, "t_final": 1})")));
  ASSERT_TRUE(sim.run().completed);
  ASSERT_EQ(sim.log("log").rows(), 1);
  EXPECT_EQ(sim.log("log")(0, 0), 1.0);
}

TEST(Run, AStepCountBeyondTheCounterIsRefusedWithTFinalAndDt) {
  // (t_final - t_start)/dt = 1e21 does not fit in the step counter (it became LONG_MIN).
  Error e = expect_error([] { compile_text(clock_log(R"({"dt": 0.1, "t_final": 1e20})")); });
  EXPECT_EQ(e.kind(), Error::Kind::Refused);
  EXPECT_EQ(e.where().file, "test.json");
  EXPECT_EQ(e.where().line, 1);
  EXPECT_NE(e.message().find("t_final = 1e+20 and dt = 0.1 make 1e+21 steps"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("2^53"), std::string::npos) << e.what();
  EXPECT_NE(e.hint().find("a larger dt or a smaller t_final"), std::string::npos) << e.what();
  // So does --t-final, and a dt of 1e-300.
  CompileOptions longer;
  longer.t_final = 1e300;
  e = expect_error([&] { compile_text(clock_log(R"({"dt": 1, "t_final": 1})"), longer); });
  EXPECT_NE(e.message().find("t_final = 1e+300 (--t-final) and dt = 1 make 1e+300 steps"), std::string::npos) << e.what();
  e = expect_error([] { compile_text(clock_log(R"({"dt": 1e-300, "t_final": 1})")); });
  EXPECT_NE(e.message().find("make 1e+300 steps"), std::string::npos) << e.what();
  // A count that fits, but times k*dt that doubles cannot tell apart near t = 1e10 (spaced 1.9e-6).
  e = expect_error([] { compile_text(clock_log(R"({"dt": 1e-7, "t_start": 1e10, "t_final": 10000000001})")); });
  EXPECT_NE(e.message().find("dt = 1e-07 is too small for times near t = 10000000001"), std::string::npos) << e.what();
  EXPECT_NE(e.message().find("1.9073486328125e-06 apart"), std::string::npos) << e.what();
  // A billion steps of 1 ms is a long run, not a refusal.
  EXPECT_EQ(compile_text(clock_log(R"({"dt": 1e-3, "t_final": 1e6})")).steps(), 1000000000L);
}

TEST(Run, LastStepRunsOutputsAndLoggingOnly) {
  const std::string text = diagram(R"({"name": "one", "type": "Constant", "params": {"value": 1}},
                                      {"name": "p", "type": "Probe"})",
                                   R"({"from": "one", "to": "p"})", R"({"dt": 0.5, "t_final": 1.5})");
  auto model = load_diagram_text(text, "probe.json", probe_registry());
  Simulator sim(compile(*model, probe_registry()));
  ASSERT_TRUE(sim.run().completed);
  auto* probe = dynamic_cast<Probe*>(sim.program().find("p")->block.get());
  ASSERT_NE(probe, nullptr);
  EXPECT_EQ(probe->outputs, 4);  // k = 0..3
  EXPECT_EQ(probe->records, 4);
  EXPECT_EQ(probe->updates, 3);  // k = 0..2: no update at k = N
  EXPECT_EQ(probe->last_update_k, 2);
  EXPECT_DOUBLE_EQ(probe->x, 1.5);  // x_3 = 3 * 0.5 * 1, not x_4 = 2
  EXPECT_EQ(probe->times, (std::vector<double>{0, 0.5, 1.0, 1.5}));
  // A second run starts again from x_0.
  ASSERT_TRUE(sim.run().completed);
  EXPECT_EQ(probe->updates, 3);
  EXPECT_DOUBLE_EQ(probe->x, 1.5);
}

TEST(Run, FailureMidwayIsReturnedWithBlockStepTimeAndLogsSoFar) {
  // u = 1 - t at dt 0.25 is exactly 0 at k = 4; Product "/" in matrix mode inverts the 1x1 u.
  const std::string text = diagram(
      R"({"name": "clk", "type": "Clock"}, {"name": "one", "type": "Constant", "params": {"value": 1}},
         {"name": "u", "type": "Sum", "params": {"signs": "+-"}},
         {"name": "inv", "type": "Product", "params": {"ops": "/", "multiplication": "matrix"}},
         {"name": "log", "type": "ToWorkspace"})",
      R"({"from": "one", "to": "u.in1"}, {"from": "clk", "to": "u.in2"}, {"from": "u", "to": "inv"},
         {"from": "inv", "to": "log"})",
      R"({"dt": 0.25, "t_final": 2})");
  Simulator sim(compile_text(text, {}, "fails.json"));
  const RunResult r = sim.run();
  EXPECT_FALSE(r.completed);
  EXPECT_EQ(r.steps_run, 4);
  ASSERT_TRUE(r.failure.has_value());
  EXPECT_EQ(r.failure->kind(), Error::Kind::RunFailed);
  EXPECT_EQ(r.failure->where().block, "inv");
  EXPECT_EQ(r.failure->where().file, "fails.json");
  EXPECT_EQ(r.failure->where().line, 3);  // where the block is written
  const std::string what = r.failure->what();
  EXPECT_NE(what.find("step 4"), std::string::npos) << what;
  EXPECT_NE(what.find("t = 1"), std::string::npos) << what;
  const Eigen::MatrixXd m = sim.log("log");
  ASSERT_EQ(m.rows(), 4);  // k = 0..3
  EXPECT_DOUBLE_EQ(m(3, 1), 4.0);  // 1 / (1 - 0.75)
}

const std::string kSetDiagram = diagram(
    R"({"name": "c", "type": "Constant", "params": {"value": "$q0"}},
       {"name": "g", "type": "Gain", "params": {"gain": "$K"}},
       {"name": "log", "type": "ToWorkspace"})",
    R"({"from": "c", "to": "g"}, {"from": "g", "to": "log"})", R"({"dt": 0.1, "t_final": 1})",
    R"("parameters": {"K": 2, "q0": [1, 2], "twoK": "2*$K"})");

// The plain loop and the solver's evaluations call Gain's, Sum's and UnitDelay's step functions
// (Block::output_function, update_function) in place of their virtual output and update: for one
// element, two and four (written out) and three (the loop over the count), two and three inputs,
// each choice of signs. The loop g = 0.5 ((s_1 v +- d) +- c), d = UnitDelay(g), v = [1, 2, 4,
// 8][..width], c = v / 4 (three signs only): with "+-" on v = 1, g = 0.5, 0.25, 0.375, 0.3125, ...;
// every value is a sum of a few powers of two, exact, so the test compares bits.
TEST(Run, TheStepLoopsDirectCallsComputeWhatTheBlocksEquationsSay) {
  for (const int width : {1, 2, 3, 4}) {
    for (const std::string signs : {"+-", "-+", "++", "--", "+-+", "-+-", "--+", "++-"}) {
      const std::vector<double> all = {1, 2, 4, 8};
      const std::vector<double> v(all.begin(), all.begin() + width);
      std::vector<double> c = v;
      for (double& e : c) e /= 4;
      const auto value = [width](const std::vector<double>& x) { return width == 1 ? Json(x[0]) : Json(x); };
      const bool three = signs.size() == 3;
      const std::string c_sink = three ? "" : R"(, {"name": "log_c", "type": "ToWorkspace"})";
      const std::string text =
          diagram(R"({"name": "v", "type": "Constant", "params": {"value": )" + value(v).dump() +
                      R"(}}, {"name": "c", "type": "Constant", "params": {"value": )" + value(c).dump() +
                      R"(}}, {"name": "s", "type": "Sum", "params": {"signs": ")" + signs +
                      R"("}}, {"name": "g", "type": "Gain", "params": {"gain": 0.5}},
                      {"name": "d", "type": "UnitDelay", "params": {"initial": )" +
                      value(std::vector<double>(v.size(), 0.0)).dump() + R"(}}, {"name": "log", "type": "ToWorkspace"})" + c_sink,
                  std::string(R"({"from": "v", "to": "s.in1"}, {"from": "d", "to": "s.in2"}, {"from": "s", "to": "g"},
                     {"from": "g", "to": "d"}, {"from": "g", "to": "log"}, )") +
                      (three ? R"({"from": "c", "to": "s.in3"})" : R"({"from": "c", "to": "log_c"})"),
                  R"({"dt": 1, "t_final": 6})");
      Simulator sim(compile_text(text));
      for (const char* path : {"s", "g", "d"}) {
        const Block& block = *sim.program().blocks()[index_of(sim.program(), path)].block;
        EXPECT_NE(block.output_function(), nullptr) << path << ": the test is of the direct calls";
      }
      EXPECT_NE(sim.program().blocks()[index_of(sim.program(), "d")].block->update_function(), nullptr);
      ASSERT_TRUE(sim.run().completed);
      const Eigen::MatrixXd m = sim.log("log");
      ASSERT_EQ(m.rows(), 7);
      ASSERT_EQ(m.cols(), width + 1);
      if (width == 1 && signs == "+-") {
        const double hand[] = {0.5, 0.25, 0.375, 0.3125, 0.34375, 0.328125, 0.3359375};
        for (int k = 0; k < 7; ++k) EXPECT_EQ(m(k, 1), hand[k]) << "k = " << k;
      }
      for (int e = 0; e < width; ++e) {
        double d = 0;
        for (int k = 0; k < 7; ++k) {
          double sum = signs[0] == '-' ? -v[e] : v[e];
          sum = signs[1] == '-' ? sum - d : sum + d;
          if (three) sum = signs[2] == '-' ? sum - c[e] : sum + c[e];
          const double g = 0.5 * sum;
          EXPECT_EQ(m(k, 1 + e), g) << "width " << width << ", signs " << signs << ", element " << e << ", k = " << k;
          d = g;
        }
      }
    }
  }
}

TEST(Set, ScalarAndVectorOverrides) {
  {
    Simulator sim(compile_text(kSetDiagram));
    ASSERT_TRUE(sim.run().completed);
    EXPECT_EQ(sim.log("log").row(0), (Eigen::RowVector3d(0, 2, 4)));
  }
  CompileOptions options;
  options.overrides.emplace_back("K", Json(500));
  options.overrides.emplace_back("q0", Json::parse("[0, 0.5]"));
  Simulator sim(compile_text(kSetDiagram, options));
  ASSERT_TRUE(sim.run().completed);
  EXPECT_EQ(sim.log("log").row(0), (Eigen::RowVector3d(0, 0, 250)));
}

TEST(Set, OverrideReachesParametersDefinedFromIt) {
  const std::string text = diagram(R"({"name": "c", "type": "Constant", "params": {"value": "$twoK"}},
                                      {"name": "log", "type": "ToWorkspace"})",
                                   R"({"from": "c", "to": "log"})", R"({"dt": 0.1, "t_final": 0})",
                                   R"("parameters": {"K": 2, "twoK": "2*$K"})");
  CompileOptions options;
  options.overrides.emplace_back("K", Json("3*pi"));
  Simulator sim(compile_text(text, options));
  ASSERT_TRUE(sim.run().completed);
  EXPECT_DOUBLE_EQ(sim.log("log")(0, 1), 6 * M_PI);
}

TEST(Set, UnknownNameIsRefusedWithDidYouMean) {
  CompileOptions options;
  options.overrides.emplace_back("qo", Json::parse("[0, 0]"));
  const Error e = expect_error([&] { compile_text(kSetDiagram, options); });
  const std::string what = e.what();
  EXPECT_NE(what.find("--set"), std::string::npos) << what;
  EXPECT_NE(what.find("'qo'"), std::string::npos) << what;
  EXPECT_NE(what.find("did you mean 'q0'?"), std::string::npos) << what;
}

TEST(Set, WrongSizedVectorIsRefusedAtTheBlock) {
  CompileOptions options;
  options.overrides.emplace_back("K", Json::parse("[[1, 2], [3, 4], [5, 6]]"));  // 3x2 gain on a 2x1
  const Error e = expect_error([&] { compile_text(kSetDiagram, options); });
  EXPECT_EQ(e.where().block, "g") << e.what();
}

TEST(TFinal, ReplacesSimulationTFinal) {
  CompileOptions options;
  options.t_final = 0.25;
  Simulator sim(compile_text(clock_log(R"({"dt": 0.05, "t_final": 10})"), options));
  EXPECT_EQ(sim.program().steps(), 5);
  EXPECT_DOUBLE_EQ(sim.program().t_final(), 0.25);
  ASSERT_TRUE(sim.run().completed);
  EXPECT_EQ(sim.log("log").rows(), 6);
  EXPECT_EQ(sim.log("log")(5, 0), 5 * 0.05);

  options.t_final = -1;  // before t_start
  const Error e = expect_error([&] { compile_text(clock_log(R"({"dt": 0.05, "t_final": 10})"), options); });
  EXPECT_NE(std::string(e.what()).find("before t_start"), std::string::npos) << e.what();
}

TEST(Run, ProgressIsReportedAndReachesTheLastStep) {
  for (long n : {1000L, 1001L, 7L}) {
    Simulator sim(compile_text(clock_log(R"({"dt": 1, "t_final": )" + std::to_string(n) + "}")));
    RunOptions options;
    std::vector<long> seen;
    seen.reserve(1000);
    options.progress = [&](long k, long total) {
      EXPECT_EQ(total, n);
      seen.push_back(k);
    };
    ASSERT_TRUE(sim.run(options).completed);
    ASSERT_FALSE(seen.empty());
    EXPECT_LE(seen.size(), 260u) << "N = " << n;
    EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
    EXPECT_EQ(seen.back(), n) << "the last call should report the last step (N = " << n << ")";
  }
}

// RunOptions::stop (docs/diagram-format.md#6-running-blockrun): the run ends after the step in
// progress, its logs complete up to that step, written as a finished run writes them.
TEST(Stop, RequestedBeforeTheRunEndsItAfterStepZero) {
  TempDir dir;
  Simulator sim(compile_text(clock_log(R"({"dt": 1, "t_final": 1000})")));
  StopRequest stop;
  stop.request(2);
  RunOptions options;
  options.out_dir = dir.path();
  options.stop = &stop;
  const RunResult r = sim.run(options);
  EXPECT_FALSE(r.completed);
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.failure);
  EXPECT_EQ(r.steps_run, 1);
  EXPECT_EQ(sim.logs().get("log").rows(), 1);
  const auto lines = read_lines(dir.path() / "log.csv");
  ASSERT_EQ(lines.size(), 2u);  // the header and step 0, on file when run() returns
  EXPECT_EQ(lines[1], "0,0");
}

TEST(Stop, RequestedAtStepKEndsTheRunRightAfterIt) {
  for (const bool on_file : {false, true}) {
    TempDir dir;
    Simulator sim(compile_text(clock_log(R"({"dt": 0.5, "t_final": 500})")));  // progress every 5 steps
    StopRequest stop;
    RunOptions options;
    if (on_file) options.out_dir = dir.path();
    options.stop = &stop;
    options.progress = [&](long k, long) {
      if (k == 10) stop.request(15);
    };
    const RunResult r = sim.run(options);
    EXPECT_TRUE(r.stopped);
    EXPECT_FALSE(r.completed);
    EXPECT_EQ(r.steps_run, 11);
    const Eigen::MatrixXd log = sim.log("log");  // read back from the file when on file
    ASSERT_EQ(log.rows(), 11);
    EXPECT_EQ(log(10, 0), 5.0);
    EXPECT_EQ(log(10, 1), 5.0);
  }
}

TEST(Stop, NotRequestedTheRunCompletes) {
  Simulator sim(compile_text(clock_log(R"({"dt": 1, "t_final": 10})")));
  StopRequest stop;
  RunOptions options;
  options.stop = &stop;
  const RunResult r = sim.run(options);
  EXPECT_TRUE(r.completed);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(sim.logs().get("log").rows(), 11);
}

}  // namespace
}  // namespace blockrun::testing

namespace blockrun::testing {
namespace {

TEST(DefaultOutDir, IsOutSlashTheNameKeptToOneFolder) {
  EXPECT_EQ(default_out_dir("scara"), std::filesystem::path("out/scara"));
  EXPECT_EQ(default_out_dir("my diagram"), std::filesystem::path("out/my diagram"));
  EXPECT_EQ(default_out_dir("../../x"), std::filesystem::path("out/.._.._x"));
  EXPECT_EQ(default_out_dir("/some/where"), std::filesystem::path("out/_some_where"));
  EXPECT_EQ(default_out_dir(".."), std::filesystem::path("out/_"));
  EXPECT_EQ(default_out_dir(""), std::filesystem::path("out/_"));
}

TEST(DefaultOutDir, IsOneSafeFolderWhateverBytesTheNameHolds) {
  // A NUL ended the path where the system read it: "..\0" was out/.. (the current folder) there.
  EXPECT_EQ(default_out_dir(std::string("..\0/x", 5)), std::filesystem::path("out/..__x"));
  EXPECT_EQ(default_out_dir(std::string("\0", 1)), std::filesystem::path("out/_"));
  EXPECT_EQ(default_out_dir("red\x1b[31m\nline\r\t\x7f"), std::filesystem::path("out/red_[31m_line___"));
  EXPECT_EQ(default_out_dir("..."), std::filesystem::path("out/_"));  // only dots: never ., .. or a hidden nothing
  EXPECT_EQ(default_out_dir(".hidden"), std::filesystem::path("out/.hidden"));
  EXPECT_EQ(default_out_dir("-rf"), std::filesystem::path("out/-rf"));  // under out/, never read as an option
  EXPECT_EQ(default_out_dir("C:\\x"), std::filesystem::path("out/C:_x"));
  // Longer than a file name may be (255 bytes): cut to 200, never inside a UTF-8 character.
  EXPECT_EQ(default_out_dir(std::string(300, 'x')), std::filesystem::path("out") / std::string(200, 'x'));
  EXPECT_EQ(default_out_dir(std::string(199, 'x') + "\xc3\xa9" + "tail"), std::filesystem::path("out") / std::string(199, 'x'));
  EXPECT_EQ(default_out_dir(std::string(300, '.')), std::filesystem::path("out/_"));
  EXPECT_EQ(default_out_dir("scara_\xc3\xa9"), std::filesystem::path("out/scara_\xc3\xa9"));  // UTF-8 letters stay
}

TEST(CompileOptionsSet, TakesJsonOrKeepsAnExpressionAndRefusesWhatIsNoAssignment) {
  CompileOptions o;
  o.set("K=500");
  o.set("q0=[0,1.5]");
  o.set("K2=2*pi");
  ASSERT_EQ(o.overrides.size(), 3u);
  EXPECT_EQ(o.overrides[0].first, "K");
  EXPECT_EQ(o.overrides[0].second, Json(500));
  EXPECT_EQ(o.overrides[1].second, Json::parse("[0,1.5]"));
  EXPECT_EQ(o.overrides[2].second, Json("2*pi"));
  try {
    o.set("K");
    FAIL() << "K without a value was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "--set needs NAME=VALUE, found 'K'");
  }
  try {
    o.set("K=1e999");
    FAIL() << "an infinite number was accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("is not a finite number"), std::string::npos) << e.what();
  }
  EXPECT_EQ(o.overrides.size(), 3u);
}

TEST(ExitStatus, ARefusalIsTwoAndARunFailureOne) {
  EXPECT_EQ(exit_status(Error("refused")), kExitRefused);
  EXPECT_EQ(exit_status(run_error("failed")), kExitRunFailed);
  EXPECT_EQ(kExitOk, 0);
  EXPECT_EQ(kExitRunFailed, 1);
  EXPECT_EQ(kExitRefused, 2);
}

}  // namespace
}  // namespace blockrun::testing

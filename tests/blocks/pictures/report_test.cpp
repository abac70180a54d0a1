// The report page's data: thinning keeps spikes, blocks carry their resolved
// parameters, sizes and sample times, Scopes their log axis, ArmAnimation's html viewer its
// frames. The page in a browser is tests/blocks/pictures/report/browser_test.py.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "blockrun.hpp"
#include "blocks/pictures/report.hpp"
#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using namespace blockrun;

namespace {

class Report : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("blockrun-report-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  static std::string read(const fs::path& file) { return test::read_text(file); }
  fs::path dir_;
};

const Json* find_block(const Json& data, const std::string& path) {
  for (const auto& b : data["blocks"])
    if (b["path"] == path) return &b;
  return nullptr;
}
const Json* find_param(const Json& block, const std::string& name) {
  for (const auto& p : block["params"])
    if (p["name"] == name) return &p;
  return nullptr;
}

TEST_F(Report, ThinningKeepsSpikesAndTheEnds) {
  const long n = 100000;
  Eigen::MatrixXd log(n, 3);
  for (long i = 0; i < n; ++i) {
    const double t = 0.001 * static_cast<double>(i);
    log(i, 0) = t;
    log(i, 1) = std::sin(t);
    log(i, 2) = 0.0;
  }
  log(54321, 1) = 50.0;   // a one-sample spike in the first series
  log(77777, 2) = -3.0;   // and one downwards in the second
  const Json j = report::thinned_log(log, false, 2000);
  const auto& t = j["t"];
  ASSERT_EQ(j["y"].size(), 2u);
  EXPECT_LE(t.size(), 2u * 2002u);  // the union of two series' ~2000 samples
  EXPECT_GT(t.size(), 1000u);
  EXPECT_EQ(t.front().get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(t.back().get<double>(), 99.999);
  double top = -1, bottom = 1;
  double t_top = 0, t_bottom = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (j["y"][0][i].get<double>() > top) top = j["y"][0][i].get<double>(), t_top = t[i].get<double>();
    if (j["y"][1][i].get<double>() < bottom) bottom = j["y"][1][i].get<double>(), t_bottom = t[i].get<double>();
  }
  EXPECT_EQ(top, 50.0);
  EXPECT_DOUBLE_EQ(t_top, 54.321);
  EXPECT_EQ(bottom, -3.0);
  EXPECT_DOUBLE_EQ(t_bottom, 77.777);
  // Six significant digits: sin(1.234) = 0.94381820937...
  Eigen::MatrixXd small(2, 2);
  small << 0, 0.94381820937, 1.234, -1e-300;
  const Json s = report::thinned_log(small, false);
  EXPECT_EQ(s["y"][0][0].get<double>(), 0.943818);
  EXPECT_EQ(s["y"][0][1].get<double>(), -1e-300);
}

TEST_F(Report, LogScaleWritesMagnitudesWithZerosAsGaps) {
  Eigen::MatrixXd log(4, 2);
  log << 0, -2e-7, 1, 0, 2, 3e-9, 3, std::nan("");
  const Json j = report::thinned_log(log, true);
  EXPECT_EQ(j["y"][0][0].get<double>(), 2e-7);
  EXPECT_TRUE(j["y"][0][1].is_null());
  EXPECT_EQ(j["y"][0][2].get<double>(), 3e-9);
  EXPECT_TRUE(j["y"][0][3].is_null());
}

TEST_F(Report, BlocksCarryResolvedParametersSizesSampleTimesAndLogs) {
  std::ofstream(dir_ / "d.json") << R"({"blockrun": 1, "name": "rep", "parameters": {"K": 2},
    "simulation": {"dt": 0.01, "t_final": 0.1},
    "blocks": [
      {"name": "c", "type": "Constant", "params": {"value": [1, 2, 3]}},
      {"name": "g", "type": "Gain", "params": {"gain": "$K"}},
      {"name": "z", "type": "UnitDelay", "sample_time": 0.05},
      {"name": "sc", "type": "Scope", "params": {"log_scale": true, "title": "error"}},
      {"name": "tw", "type": "ToWorkspace"}],
    "links": [{"from": "c", "to": "g"}, {"from": "g", "to": ["z", "tw"]}, {"from": "z", "to": "sc"}]})";
  Registry registry = standard_registry();
  auto model = load_diagram((dir_ / "d.json").string(), registry);
  CompileOptions options;
  options.overrides.emplace_back("K", Json(7));
  Simulator sim(compile(*model, registry, options));
  RunOptions run;
  run.out_dir = dir_;
  const RunResult result = sim.run(run);
  ASSERT_TRUE(result.completed);
  const Json data = report::report_data(*model, registry, sim, result);

  const Json* g = find_block(data, "g");
  ASSERT_NE(g, nullptr);
  EXPECT_EQ((*g)["type"], "Gain");
  EXPECT_EQ((*g)["family"], "math");
  const Json* gain = find_param(*g, "gain");
  ASSERT_NE(gain, nullptr);
  EXPECT_EQ((*gain)["value"].get<double>(), 7.0);  // $K after --set K=7
  EXPECT_TRUE((*gain)["given"].get<bool>());
  EXPECT_EQ((*g)["inputs"][0]["size"], Json::array({3, 1}));
  EXPECT_EQ((*g)["inputs"][0]["from"], "c.out");
  EXPECT_EQ((*g)["outputs"][0]["size"], Json::array({3, 1}));
  EXPECT_DOUBLE_EQ((*g)["period"].get<double>(), 0.01);

  const Json* z = find_block(data, "z");
  ASSERT_NE(z, nullptr);
  EXPECT_DOUBLE_EQ((*z)["period"].get<double>(), 0.05);
  EXPECT_TRUE((*z)["state"].get<bool>());
  const Json* c = find_block(data, "c");
  EXPECT_EQ((*find_param(*c, "value"))["value"], Json::array({1.0, 2.0, 3.0}));

  EXPECT_EQ((*find_block(data, "tw"))["log"], "tw");
  ASSERT_EQ(data["plots"].size(), 2u);
  for (const auto& p : data["plots"]) {
    if (p["name"] == "sc") {
      EXPECT_TRUE(p["log_scale"].get<bool>());
      EXPECT_EQ(p["title"], "error");
      EXPECT_EQ(p["type"], "Scope");
      EXPECT_EQ(p["rows"].get<long>(), 11);  // a sink runs at the base rate: every step
    } else {
      EXPECT_EQ(p["name"], "tw");
      EXPECT_FALSE(p["log_scale"].get<bool>());
      EXPECT_EQ(p["data"]["y"].size(), 3u);
      EXPECT_EQ(p["data"]["y"][2][0].get<double>(), 21.0);  // 3 * 7
    }
  }
  EXPECT_EQ(data["run"]["steps_run"].get<long>(), 11);

  const fs::path page = report::write_report(*model, registry, sim, result, dir_);
  const std::string html = read(page);
  EXPECT_EQ(page, dir_ / "index.html");
  EXPECT_NE(html.find("id=\"blockrun-data\""), std::string::npos);
  EXPECT_NE(html.find("uPlot"), std::string::npos);
  EXPECT_NE(html.find("THREE"), std::string::npos);
  EXPECT_EQ(html.find("src=\""), std::string::npos);  // nothing loaded from elsewhere
}

TEST_F(Report, ThePageCannotBeClosedEarlyByItsData) {
  Json data;
  data["name"] = "</script><script>alert(1)</script>";
  const std::string html = report::page("t", data, false);
  EXPECT_EQ(html.find("</script><script>alert"), std::string::npos);
  EXPECT_NE(html.find("<\\/script><script>alert(1)<\\/script>"), std::string::npos);
}

TEST_F(Report, ArmAnimationWritesTheViewerAloneAsHtml) {
  std::ofstream(dir_ / "d.json") << R"({"blockrun": 1, "name": "armhtml", "simulation": {"dt": 0.01, "t_final": 1},
    "robots": {"planar": {"joints": [{"type": "revolute", "a": 1, "alpha": 0, "d": 0},
                                     {"type": "revolute", "a": 0.5, "alpha": 0, "d": 0}]}},
    "blocks": [
      {"name": "q", "type": "Ramp", "params": {"slope": [1, 0]}},
      {"name": "arm", "type": "ArmAnimation", "params": {"robot": "planar", "fps": 10, "format": "html"}}],
    "links": [{"from": "q", "to": "arm"}]})";
  Registry registry = standard_registry();
  auto model = load_diagram((dir_ / "d.json").string(), registry);
  Simulator sim(compile(*model, registry));
  RunOptions run;
  run.out_dir = dir_;
  const RunResult result = sim.run(run);
  ASSERT_TRUE(result.completed);
  ASSERT_TRUE(fs::exists(dir_ / "arm.html"));
  EXPECT_NE(std::find(result.files.begin(), result.files.end(), dir_ / "arm.html"), result.files.end());
  const std::string html = read(dir_ / "arm.html");
  EXPECT_NE(html.find("THREE"), std::string::npos);
  EXPECT_EQ(html.find("uPlot.min"), std::string::npos);  // the viewer alone: no plot library
  const Json data = report::report_data(*model, registry, sim, result);
  ASSERT_EQ(data["arms"].size(), 1u);
  const Json& a = data["arms"][0];
  ASSERT_EQ(a["t"].size(), 11u);  // one frame every 0.1 s over 1 s
  EXPECT_DOUBLE_EQ(a["t"][10].get<double>(), 1.0);
  EXPECT_EQ(a["joint_types"], Json::array({"revolute", "revolute"}));
  // At t = 1: q = (1, 0), the tool at (1.5 cos 1, 1.5 sin 1, 0).
  const Json& ee = a["ee"];
  ASSERT_EQ(ee.size(), 33u);
  EXPECT_NEAR(ee[30].get<double>(), 1.5 * std::cos(1.0), 1e-5);
  EXPECT_NEAR(ee[31].get<double>(), 1.5 * std::sin(1.0), 1e-5);
  // The links' polyline: base, frame 1 (the elbow at (cos 1, sin 1)), frame 2, tool.
  const Json& links = a["links"][10];
  ASSERT_GE(links.size(), 9u);
  EXPECT_NEAR(links[3].get<double>(), std::cos(1.0), 1e-5);
  EXPECT_NEAR(links[4].get<double>(), std::sin(1.0), 1e-5);
}

}  // namespace

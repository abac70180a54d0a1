// Pictures: each one is made and is not blank. Decoded with ImageMagick: "%w %h %k"
// gives width, height and the number of colours, one line per GIF frame as it shows on screen
// (coalesced: a frame stores only what changed).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "blockrun.hpp"
#include "blocks/sinks/arm_animation.hpp"
#include "tests/support/support.hpp"

namespace fs = std::filesystem;
using namespace blockrun;

namespace {

struct Picture {
  int width = 0, height = 0;
  long colours = 0;
};

std::vector<Picture> identify(const fs::path& file) {
  const std::string command = "convert '" + file.string() + "' -coalesce -format '%w %h %k\\n' info: 2>/dev/null";
  std::vector<Picture> frames;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return frames;
  std::array<char, 256> line{};
  while (std::fgets(line.data(), line.size(), pipe)) {
    Picture p;
    if (std::sscanf(line.data(), "%d %d %ld", &p.width, &p.height, &p.colours) == 3) frames.push_back(p);
  }
  pclose(pipe);
  return frames;
}

const char* const kScara = R"({
  "name": "scara", "base": { "translation": [0, 0, 1] },
  "joints": [
    { "type": "revolute",  "a": 0.5, "alpha": 0, "d": 0, "limits": ["-pi/2", "pi/2"] },
    { "type": "revolute",  "a": 0.5, "alpha": 0, "d": 0, "limits": ["-pi/2", "pi/4"] },
    { "type": "prismatic", "a": 0, "alpha": 0, "theta": 0, "scale": -1, "limits": [0.25, 1] },
    { "type": "revolute",  "a": 0, "alpha": 0, "d": 0, "limits": ["-2*pi", "2*pi"] } ] })";

class Visual : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!have("gnuplot") || !have("dot") || !have("convert")) GTEST_SKIP() << "gnuplot, dot or ImageMagick missing";
    dir_ = fs::temp_directory_path() / ("blockrun-visual-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_);
  }
  static bool have(const std::string& program) {
    return test::have_program(program);
  }

  // A diagram with `blocks` and `links` (JSON text) run to t_final with out dir `dir_`.
  RunResult run(const std::string& blocks, const std::string& links, double t_final, double dt = 0.01,
                Simulator** keep = nullptr) {
    const std::string text = std::string(R"({"blockrun": 1, "name": "visual", "simulation": {"dt": )") +
                             std::to_string(dt) + R"(, "t_final": )" + std::to_string(t_final) +
                             R"(}, "robots": {"scara": )" + kScara + R"(}, "blocks": [)" + blocks +
                             R"(], "links": [)" + links + "]}";
    fs::path file = dir_ / "visual.json";
    std::ofstream(file) << text;
    auto model = load_diagram(file.string(), registry_);
    simulator_ = std::make_unique<Simulator>(compile(*model, registry_));
    RunOptions options;
    options.out_dir = dir_;
    if (keep) *keep = simulator_.get();
    return simulator_->run(options);
  }

  Registry registry_ = standard_registry();
  std::unique_ptr<Simulator> simulator_;
  fs::path dir_;
};

const char* const kSine3 =
    R"({"name": "s", "type": "Sine", "params": {"amplitude": [1, 0.5, 0.001], "frequency": [6, 3, 12], "bias": [0, 0.2, 0]}})";

TEST_F(Visual, ScopeDrawsOnePanelPerComponentToPngAndSvg) {
  auto r = run(std::string(kSine3) + R"(, {"name": "sc", "type": "Scope", "params": {"labels": ["x [m]", "y [m]", "phi [rad]"]}})",
               R"({"from": "s", "to": "sc"})", 2.0);
  ASSERT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
  const auto png = identify(dir_ / "sc.png");
  ASSERT_EQ(png.size(), 1u);
  EXPECT_GE(png[0].width, 900);
  EXPECT_LE(png[0].width, 1400);
  EXPECT_GE(png[0].height, 600);  // three stacked panels
  EXPECT_LE(png[0].height, 1000);
  EXPECT_GT(png[0].colours, 8);   // lines, text, grid: not a blank page
  const std::string svg = test::read_text(dir_ / "sc.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("phi [rad]"), std::string::npos);
  EXPECT_NE(svg.find("t [s]"), std::string::npos);
  EXPECT_NE(svg.find(">sc<"), std::string::npos);  // the title, by default the block's name
  // The CSV stays a ToWorkspace log, complete.
  EXPECT_EQ(simulator_->log("sc").rows(), 201);
  EXPECT_NE(std::find(r.files.begin(), r.files.end(), dir_ / "sc.png"), r.files.end());
}

TEST_F(Visual, ScopeLogScaleOverlayAndGridLayouts) {
  // A zero component on a log axis is drawn as "nothing to draw", not a gnuplot failure.
  auto r = run(R"({"name": "s", "type": "Sine", "params": {"amplitude": [1e-6, 0, 2]}},
                  {"name": "err", "type": "Scope", "params": {"log_scale": true, "title": "tracking error", "labels": ["ex [m]", "ey [m]", "ez [m]"]}},
                  {"name": "ov", "type": "Scope", "params": {"layout": "overlay"}},
                  {"name": "grid", "type": "Scope", "params": {"layout": [2, 2]}})",
               R"({"from": "s", "to": ["err", "ov", "grid"]})", 1.0);
  ASSERT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
  for (const char* name : {"err", "ov", "grid"}) {
    const auto png = identify(dir_ / (std::string(name) + ".png"));
    ASSERT_EQ(png.size(), 1u) << name;
    EXPECT_GT(png[0].colours, 8) << name;
  }
  EXPECT_LE(identify(dir_ / "ov.png")[0].height, 600);   // one panel
  EXPECT_GE(identify(dir_ / "grid.png")[0].width, 900);  // two columns
  const std::string svg = test::read_text(dir_ / "err.svg");
  EXPECT_NE(svg.find("|ex| [m]"), std::string::npos);
  EXPECT_NE(svg.find("tracking error"), std::string::npos);
  EXPECT_NE(svg.find("nothing to draw"), std::string::npos);
}

TEST_F(Visual, ScopeRefusesABadLayout) {
  try {
    run(std::string(kSine3) + R"(, {"name": "sc", "type": "Scope", "params": {"layout": "overlayy"}})",
        R"({"from": "s", "to": "sc"})", 0.1);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("layout"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("overlay"), std::string::npos) << e.what();
  }
  try {
    run(std::string(kSine3) + R"(, {"name": "sc", "type": "Scope", "params": {"layout": [1, 2]}})",
        R"({"from": "s", "to": "sc"})", 0.1);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no room for 3 signals"), std::string::npos) << e.what();
  }
}

TEST_F(Visual, ScopeWithoutAnOutDirOnlyLogs) {
  const std::string text = std::string(R"({"blockrun": 1, "name": "v", "simulation": {"dt": 0.1, "t_final": 1},
      "blocks": [)") + kSine3 + R"(, {"name": "sc", "type": "Scope"}], "links": [{"from": "s", "to": "sc"}]})";
  auto model = load_diagram_text(text, (dir_ / "v.json").string(), registry_);
  Simulator sim(compile(*model, registry_));
  auto r = sim.run();
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(sim.log("sc").rows(), 11);
  EXPECT_TRUE(r.files.empty());
}

TEST_F(Visual, PlotLogsDrawsEveryToWorkspaceButLeavesScopesAlone) {
  Simulator* sim = nullptr;
  auto r = run(std::string(kSine3) + R"(, {"name": "log", "type": "ToWorkspace"},
               {"name": "sc", "type": "Scope", "params": {"log_scale": true}})",
               R"({"from": "s", "to": ["log", "sc"]})", 1.0, 0.01, &sim);
  ASSERT_TRUE(r.completed);
  const auto before = fs::last_write_time(dir_ / "sc.png");
  const auto files = plot_logs(sim->logs(), dir_);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0], dir_ / "log.png");
  EXPECT_GT(identify(dir_ / "log.png").at(0).colours, 8);
  EXPECT_EQ(fs::last_write_time(dir_ / "sc.png"), before);  // the Scope's log-scale picture stays
}

TEST_F(Visual, ThinningKeepsSpikesAndFewPoints) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(1000000);
  y[123457] = 5;
  y[777777] = -3;
  const auto keep = pictures::thin_indices(y, 4000);
  EXPECT_LE(keep.size(), 4002u);
  EXPECT_NE(std::find(keep.begin(), keep.end(), 123457), keep.end());
  EXPECT_NE(std::find(keep.begin(), keep.end(), 777777), keep.end());
  EXPECT_EQ(keep.front(), 0);
  EXPECT_EQ(keep.back(), 999999);
  EXPECT_TRUE(std::is_sorted(keep.begin(), keep.end()));
  EXPECT_EQ(pictures::thin_indices(y.head(100), 4000).size(), 100u);
}

const char* const kArmQ =
    R"({"name": "q", "type": "Sine", "params": {"amplitude": [0.8, 0.6, 0.2, 1], "frequency": [3, 5, 4, 2], "bias": [0, -0.5, 0.5, 0]}})";

TEST_F(Visual, ArmAnimationHasOneFrameEveryOneOverFpsSeconds) {
  std::ofstream(dir_ / "desired.csv") << "t,x,y,z\n0,0.5,0.5,0.5\n1,0.6,0.4,0.4\n2,0.7,0.2,0.3\n";
  auto r = run(std::string(kArmQ) + R"(, {"name": "arm", "type": "ArmAnimation",
               "params": {"robot": "scara", "fps": 10, "size": [320, 270], "desired": "desired.csv"}})",
               R"({"from": "q", "to": "arm"})", 1.0, 0.001);
  ASSERT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
  const auto frames = identify(dir_ / "arm.gif");
  ASSERT_EQ(frames.size(), 11u);  // t = 0, 0.1, ..., 1.0
  for (const auto& f : frames) {
    EXPECT_EQ(f.width, 320);
    EXPECT_EQ(f.height, 270);
    EXPECT_GT(f.colours, 4);
  }
  EXPECT_NE(std::find(r.files.begin(), r.files.end(), dir_ / "arm.gif"), r.files.end());
}

// The desired path is CSV as FromWorkspace's (docs/diagram-format.md#41-sources): a quoted
// header and a byte order mark are read; a value that is no number is refused at its line and
// CSV column.
TEST_F(Visual, ArmAnimationReadsAQuotedDesiredHeaderAndRefusesANonNumberAtItsColumn) {
  const std::string arm = std::string(kArmQ) + R"(, {"name": "arm", "type": "ArmAnimation",
               "params": {"robot": "scara", "fps": 10, "size": [160, 135], "desired": "desired.csv"}})";
  std::ofstream(dir_ / "desired.csv") << "\xEF\xBB\xBF\"t\",\"x\",\"y\",\"z\"\r\n0,0.5,0.5,0.5\r\n1,\"0.6\",0.4,0.4\r\n";
  const auto r = run(arm, R"({"from": "q", "to": "arm"})", 0.1);
  ASSERT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
  std::ofstream(dir_ / "desired.csv", std::ios::trunc) << "t,x,y,z\n0,0.5,0.5,0.5\n1,0.6,n/a,0.4\n";
  try {
    run(arm, R"({"from": "q", "to": "arm"})", 0.1);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "column 'y' is not a finite number") << e.what();
    EXPECT_EQ(e.where().line, 3) << e.what();
    EXPECT_EQ(e.where().column, 3) << e.what();
  }
}

TEST_F(Visual, ArmAnimationAfterAFailedRunShowsWhatWasRecorded) {
  // 1/(0.5 - t) in matrix mode: singular at t = 0.5, which stops the run there.
  auto r = run(std::string(kArmQ) + R"(, {"name": "arm", "type": "ArmAnimation", "params": {"robot": "scara", "fps": 10, "size": [200, 200]}},
                {"name": "ramp", "type": "Ramp", "params": {"slope": -1, "initial": 0.5}},
                {"name": "inv", "type": "Product", "params": {"ops": "/", "multiplication": "matrix"}},
                {"name": "log", "type": "ToWorkspace"})",
               R"({"from": "q", "to": "arm"}, {"from": "ramp", "to": "inv"}, {"from": "inv", "to": "log"})", 1.0, 0.01);
  ASSERT_FALSE(r.completed);
  const auto frames = identify(dir_ / "arm.gif");
  EXPECT_EQ(frames.size(), 5u);  // t = 0 .. 0.4; the run stopped at t = 0.5
}

TEST_F(Visual, ArmAnimationFrameCountIsBoundedForLongRuns) {
  EXPECT_EQ(blocks::ArmAnimation::frame_count(5.0, 30, 1800), 151);
  EXPECT_EQ(blocks::ArmAnimation::frame_count(600.0, 30, 1800), 1800);  // 10 minutes: capped
  EXPECT_EQ(blocks::ArmAnimation::frame_count(0.0, 30, 1800), 1);
}

TEST_F(Visual, ArmAnimationSaysWhichFormatsItOffers) {
  std::string doc;  // the description with its line wrapping undone
  std::istringstream words(describe_block(registry_.get("ArmAnimation")));
  for (std::string w; words >> w;) doc += (doc.empty() ? "" : " ") + w;
  EXPECT_NE(doc.find("gif (default), mp4 (needs ffmpeg, package ffmpeg) and html"), std::string::npos) << doc;
  try {
    run(std::string(kArmQ) + R"(, {"name": "arm", "type": "ArmAnimation", "params": {"robot": "scara", "format": "avi"}})",
        R"({"from": "q", "to": "arm"})", 0.1);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'avi' is not offered by this build"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gif, mp4, html"), std::string::npos) << e.what();
  }
}

TEST_F(Visual, ArmAnimationAsMp4) {
  if (!have("ffmpeg") || !have("ffprobe")) GTEST_SKIP() << "ffmpeg missing";
  auto r = run(std::string(kArmQ) + R"(, {"name": "arm", "type": "ArmAnimation", "params": {"robot": "scara", "fps": 10, "format": "mp4", "size": [320, 270]}})",
               R"({"from": "q", "to": "arm"})", 0.5, 0.01);
  ASSERT_TRUE(r.completed) << (r.failure ? r.failure->what() : "");
  FILE* pipe = popen(("ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 '" +
                      (dir_ / "arm.mp4").string() + "'").c_str(), "r");
  ASSERT_TRUE(pipe);
  int frames = 0;
  EXPECT_EQ(std::fscanf(pipe, "%d", &frames), 1);
  pclose(pipe);
  EXPECT_EQ(frames, 6);
  // In its colours: the links blue, the end effector's ring red, and many more pixels of the
  // links (a canvas's bytes handed to ffmpeg in the wrong order swap the two).
  pipe = popen(("ffmpeg -v error -i '" + (dir_ / "arm.mp4").string() + "' -vframes 1 -f rawvideo -pix_fmt rgb24 -").c_str(), "r");
  ASSERT_TRUE(pipe);
  long blue = 0, red = 0;
  for (int r, g, b; (r = std::fgetc(pipe)) != EOF && (g = std::fgetc(pipe)) != EOF && (b = std::fgetc(pipe)) != EOF;) {
    blue += b > r + 80 && b > g + 40;
    red += r > g + 80 && r > b + 80;
  }
  pclose(pipe);
  EXPECT_GT(red, 10);
  EXPECT_GT(blue, 3 * red) << blue << " blue pixels, " << red << " red";
}

TEST_F(Visual, DrawShowsEveryBlockPortAndSubsystem) {
  const std::string text = R"({"blockrun": 1, "name": "drawn", "description": "a diagram to draw",
    "simulation": {"dt": 0.1, "t_final": 1},
    "blocks": [
      {"name": "src", "type": "Constant", "params": {"value": 2}},
      {"name": "inner", "type": "Subsystem", "params": {"diagram": {
         "blocks": [
           {"name": "u", "type": "Inport", "params": {"port": "u"}},
           {"name": "twice", "type": "Gain", "params": {"gain": 2}},
           {"name": "y", "type": "Outport", "params": {"port": "y"}}],
         "links": [{"from": "u", "to": "twice"}, {"from": "twice", "to": "y"}]}}},
      {"name": "add", "type": "Sum", "params": {"signs": "+-"}},
      {"name": "logged", "type": "ToWorkspace"}],
    "links": [{"from": "src", "to": ["inner.u", "add.in1"]}, {"from": "inner.y", "to": "add.2"}, {"from": "add", "to": "logged"}]})";
  auto model = load_diagram_text(text, (dir_ / "drawn.json").string(), registry_);
  const fs::path svg = draw_diagram(*model, registry_, dir_);
  EXPECT_EQ(svg, dir_ / "drawn.svg");
  const std::string s = test::read_text(svg);
  for (const char* name : {"src", "inner", "twice", "add", "logged", "Inport", "Outport", "Subsystem", "in1", "in2", "Sum", "Gain"})
    EXPECT_NE(s.find(name), std::string::npos) << name;
  EXPECT_NE(s.find("cluster"), std::string::npos);
  const auto png = identify(dir_ / "drawn.png");
  ASSERT_EQ(png.size(), 1u);
  EXPECT_GT(png[0].colours, 4);
  EXPECT_GT(png[0].width, 200);
}

// The fill of node `name` in a Graphviz SVG: the first fill after its <title>.
std::string node_fill(const std::string& svg, const std::string& name) {
  const auto title = svg.find("<title>" + name + "</title>");
  if (title == std::string::npos) return "no node " + name;
  const auto fill = svg.find("fill=\"", title);
  return fill == std::string::npos ? "no fill" : svg.substr(fill + 6, svg.find('"', fill + 6) - fill - 6);
}

// The text lines of node `name` in a Graphviz SVG, up to the next node.
std::vector<std::string> node_texts(const std::string& svg, const std::string& name) {
  std::vector<std::string> texts;
  auto at = svg.find("<title>" + name + "</title>");
  const auto end = at == std::string::npos ? at : svg.find("class=\"node\"", at);
  while (at != std::string::npos && (at = svg.find("<text", at)) < end) {
    const auto from = svg.find('>', at) + 1;
    texts.push_back(svg.substr(from, svg.find("</text>", from) - from));
    at = from;
  }
  return texts;
}

bool has_text(const std::vector<std::string>& texts, const std::string& text) {
  return std::find(texts.begin(), texts.end(), text) != texts.end();
}

TEST_F(Visual, DrawColoursEveryFamilyAndShowsKeyParameters) {
  // A block type of the user's own, in a family of its own: Gain's behaviour under another name.
  BlockInfo mine = *registry_.find("Gain");
  mine.type = "Doubler";
  mine.family = "mine";
  registry_.add(mine);
  const std::string text = R"({"blockrun": 1, "name": "families", "simulation": {"dt": 0.05, "t_final": 1},
    "parameters": {"K": 1000},
    "blocks": [
      {"name": "c", "type": "Constant", "params": {"value": 2}},
      {"name": "m", "type": "Constant", "params": {"value": [[1, 2, 3], [4, 5, 6], [7, 8, 9], [1, 1, 1]]}},
      {"name": "gm", "type": "Gain", "params": {"gain": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "multiplication": "matrix"}},
      {"name": "k", "type": "Gain", "params": {"gain": "$K"}},
      {"name": "add", "type": "Sum", "params": {"signs": "+-"}},
      {"name": "div", "type": "Product", "params": {"ops": "*/"}},
      {"name": "integral", "type": "Integrator", "params": {"initial": 0.5}},
      {"name": "held", "type": "UnitDelay", "sample_time": 0.1, "params": {"initial": 3}},
      {"name": "late", "type": "DiscreteIntegrator", "sample_time": [0.2, 0.05], "params": {"gain": 2}},
      {"name": "less", "type": "RelationalOperator", "params": {"operator": "<"}},
      {"name": "table", "type": "Lookup1D", "params": {"breakpoints": [0, 1, 2], "table": [0, 1, 4]}},
      {"name": "twice", "type": "Doubler", "params": {"gain": 2}},
      {"name": "log", "type": "ToWorkspace"}, {"name": "log_m", "type": "ToWorkspace"},
      {"name": "log_less", "type": "ToWorkspace"}, {"name": "log_late", "type": "ToWorkspace"}],
    "links": [{"from": "c", "to": ["k", "add.in1", "div.in1", "less.in1", "table", "twice", "held", "late"]},
              {"from": "k", "to": ["add.in2", "div.in2", "less.in2"]}, {"from": "m", "to": "gm"}, {"from": "gm", "to": "log_m"},
              {"from": "add", "to": "integral"}, {"from": "integral", "to": "log"}, {"from": "less", "to": "log_less"},
              {"from": "late", "to": "log_late"}]})";
  auto model = load_diagram_text(text, (dir_ / "families.json").string(), registry_);
  ASSERT_NO_THROW(compile(*model, registry_));  // so the drawing shows the resolved values
  const std::string svg = test::read_text(draw_diagram(*model, registry_, dir_));

  // Every family has a colour of its own, none of them white; a user's family the fallback.
  const std::map<std::string, std::string> family_of = {
      {"c", "sources"}, {"k", "math"},  {"integral", "continuous"}, {"held", "discrete"}, {"less", "logic"},
      {"table", "lookup"}, {"log", "sinks"}, {"twice", "mine"}};
  std::map<std::string, std::string> colour_of;
  for (const auto& [block, family] : family_of) {
    const std::string fill = node_fill(svg, block);
    EXPECT_EQ(fill.size(), 7u) << block << ": " << fill;
    EXPECT_NE(fill, "#ffffff") << block << " (" << family << ") is drawn white";
    for (const auto& [other, colour] : colour_of) EXPECT_NE(fill, colour) << family << " and " << other << " look alike";
    colour_of[family] = fill;
  }
  EXPECT_EQ(node_fill(svg, "add"), colour_of["math"]);
  EXPECT_EQ(node_fill(svg, "late"), colour_of["discrete"]);

  // The key parameters, resolved ($K is 1000), and the sample times.
  for (const auto& [block, line] : std::vector<std::pair<std::string, std::string>>{
           {"c", "value = 2"}, {"m", "value = 4×3"}, {"k", "gain = 1000"}, {"gm", "gain = 4×4"},
           {"add", "signs = +&#45;"}, {"div", "ops = */"}, {"integral", "initial = 0.5"},
           {"held", "initial = 3, Ts = 0.1"}, {"late", "gain = 2, Ts = [0.2, 0.05]"}, {"less", "operator = &lt;"}})
    EXPECT_TRUE(has_text(node_texts(svg, block), line)) << block << ": " << ::testing::PrintToString(node_texts(svg, block));
  // Nothing for a block without key parameters (a user's type too), and no sample time for one
  // that runs every step.
  EXPECT_EQ(node_texts(svg, "table"), (std::vector<std::string>{"in", "table", "(Lookup1D)", "out"}));
  EXPECT_EQ(node_texts(svg, "twice"), (std::vector<std::string>{"in", "twice", "(Doubler)", "out"}));
  EXPECT_EQ(node_texts(svg, "integral").size(), 5u);
}

// PATH emptied: every program is missing. The refusal names the program and the package.
class NoPath : public Visual {
 protected:
  void SetUp() override {
    Visual::SetUp();
    if (IsSkipped()) return;
    const char* p = std::getenv("PATH");
    saved_ = p ? p : "";
    ::setenv("PATH", "", 1);
  }
  void TearDown() override {
    ::setenv("PATH", saved_.c_str(), 1);
    Visual::TearDown();
  }
  std::string saved_;
};

TEST_F(NoPath, AScopeIsRefusedBeforeTheFirstStep) {
  try {
    run(std::string(kSine3) + R"(, {"name": "sc", "type": "Scope"})", R"({"from": "s", "to": "sc"})", 0.1);
    FAIL() << "accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("gnuplot is not installed"), std::string::npos) << what;
    EXPECT_NE(what.find("apt-get install gnuplot-nox"), std::string::npos) << what;
    EXPECT_NE(what.find("sc"), std::string::npos) << what;
  }
}

TEST_F(NoPath, APlainRunNeedsNoProgram) {
  auto r = run(std::string(kSine3) + R"(, {"name": "log", "type": "ToWorkspace"})", R"({"from": "s", "to": "log"})", 0.1);
  EXPECT_TRUE(r.completed);
}

TEST_F(NoPath, DrawAndPlotNameTheirPrograms) {
  const std::string text = R"({"blockrun": 1, "name": "d", "simulation": {"dt": 0.1, "t_final": 1},
    "blocks": [{"name": "c", "type": "Constant", "params": {"value": 1}}, {"name": "log", "type": "ToWorkspace"}],
    "links": [{"from": "c", "to": "log"}]})";
  auto model = load_diagram_text(text, (dir_ / "d.json").string(), registry_);
  try {
    draw_diagram(*model, registry_, dir_);
    FAIL() << "drew";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("dot is not installed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("apt-get install graphviz"), std::string::npos) << e.what();
  }
  Simulator sim(compile(*model, registry_));
  RunOptions options;
  options.out_dir = dir_;
  ASSERT_TRUE(sim.run(options).completed);
  try {
    plot_logs(sim.logs(), dir_);
    FAIL() << "plotted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot is not installed (needed for --plot"), std::string::npos) << e.what();
  }
}

TEST_F(NoPath, AnMp4NeedsFfmpeg) {
  ::setenv("PATH", saved_.c_str(), 1);
  const auto gnuplot = pictures::require_program("gnuplot", "gnuplot-nox", "a test");
  // Only gnuplot on PATH: the folder of a link to it.
  const fs::path bin = dir_ / "bin";
  fs::create_directories(bin);
  fs::create_symlink(gnuplot, bin / "gnuplot");
  ::setenv("PATH", bin.c_str(), 1);
  try {
    run(std::string(kArmQ) + R"(, {"name": "arm", "type": "ArmAnimation", "params": {"robot": "scara", "format": "mp4"}})",
        R"({"from": "q", "to": "arm"})", 0.1);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg is not installed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("apt-get install ffmpeg"), std::string::npos) << e.what();
  }
}

}  // namespace

// The real `blockrun` binary on the common blocks' (docs/diagram-format.md#48-simulinks-common-blocks) bad inputs (and enabled subsystems'
// enable / on_enable, the Integrator's reset, x0 and state port): each is refused with exit
// status 2, naming the block, the parameter or port, and what was probably meant; a Fcn whose
// result is not finite stops the run with exit 1, naming the block and the time.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

const fs::path kBinary = fs::path(BLOCKRUN_BINARY_DIR) / "blockrun";

struct Outcome {
  int status = -1;
  std::string err;
};

// Writes `diagram` to a scratch folder as bad.json and runs blockrun on it there.
Outcome run(const Json& diagram) {
  std::random_device rd;
  const fs::path dir = fs::temp_directory_path() / ("blockrun_common_" + std::to_string(rd()) + std::to_string(rd()));
  fs::create_directories(dir);
  std::ofstream(dir / "bad.json") << diagram.dump(2);
  const std::string command = "cd '" + dir.string() + "' && exec '" + kBinary.string() +
                              "' bad.json --quiet >stdout.txt 2>stderr.txt </dev/null";
  const int raw = std::system(command.c_str());
  Outcome o;
  if (raw != -1 && WIFEXITED(raw)) o.status = WEXITSTATUS(raw);
  std::ifstream in(dir / "stderr.txt");
  std::stringstream s;
  s << in.rdbuf();
  o.err = s.str();
  std::error_code ec;
  fs::remove_all(dir, ec);
  return o;
}

// source -> the block under test -> a ToWorkspace.
Json diagram(const Json& source_value, const std::string& type, const Json& params, double dt = 0.1) {
  return {{"blockrun", 1},
          {"simulation", {{"dt", dt}, {"t_final", 1}}},
          {"blocks",
           {{{"name", "src"}, {"type", "Constant"}, {"params", {{"value", source_value}}}},
            {{"name", "blk"}, {"type", type}, {"params", params}},
            {{"name", "log"}, {"type", "ToWorkspace"}}}},
          {"links", {{{"from", "src"}, {"to", "blk"}}, {{"from", "blk"}, {"to", "log"}}}}};
}

// src -> integrator 'i' (its `in`) -> log, src also on each of `inputs` ("i.x0"), 'i.state'
// to a second log when `state_link`.
Json integrator_diagram(const Json& params, const std::vector<std::string>& inputs, bool state_link = false) {
  Json to = {"i.in"};
  for (const auto& in : inputs) to.push_back(in);
  Json blocks = {{{"name", "src"}, {"type", "Constant"}, {"params", {{"value", 1}}}},
                 {{"name", "i"}, {"type", "Integrator"}, {"params", params}},
                 {{"name", "log"}, {"type", "ToWorkspace"}}};
  Json links = {{{"from", "src"}, {"to", to}}, {{"from", "i.out"}, {"to", "log"}}};
  if (state_link) {
    blocks.push_back({{"name", "log_state"}, {"type", "ToWorkspace"}});
    links.push_back({{"from", "i.state"}, {"to", "log_state"}});
  }
  return {{"blockrun", 1}, {"simulation", {{"dt", 0.1}, {"t_final", 1}, {"solver", "ode4"}}}, {"blocks", blocks}, {"links", links}};
}

// c -> sub (a Subsystem with `params` besides its diagram: u -> Gain -> y) -> log, c also on
// sub.enable when `enable_link` (or sub.y on it when `feedback`).
Json subsystem_diagram(Json params, bool enable_link, bool feedback = false) {
  params["diagram"] = {{"blocks",
                        {{{"name", "u"}, {"type", "Inport"}},
                         {{"name", "g"}, {"type", "Gain"}},
                         {{"name", "y"}, {"type", "Outport"}}}},
                       {"links", {{{"from", "u"}, {"to", "g"}}, {{"from", "g"}, {"to", "y"}}}}};
  Json links = {{{"from", "c"}, {"to", enable_link && !feedback ? Json({"sub.u", "sub.enable"}) : Json("sub.u")}},
                {{"from", "sub.y"}, {"to", feedback ? Json({"log", "sub.enable"}) : Json("log")}}};
  return {{"blockrun", 1},
          {"simulation", {{"dt", 0.1}, {"t_final", 1}}},
          {"blocks",
           {{{"name", "c"}, {"type", "Constant"}, {"params", {{"value", 1}}}},
            {{"name", "sub"}, {"type", "Subsystem"}, {"params", params}},
            {{"name", "log"}, {"type", "ToWorkspace"}}}},
          {"links", links}};
}

struct Case {
  std::string name;
  Json diagram;
  int status;
  std::vector<std::string> expected;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

const std::vector<Case>& catalogue() {
  static const std::vector<Case> cases = {
      {"breakpoints_not_increasing", diagram(0, "Lookup1D", {{"breakpoints", {0, 2, 1}}, {"table", {1, 2, 3}}}), 2,
       {"bad.json:", "block 'blk' (Lookup1D)", "parameter 'breakpoints'", "not strictly increasing"}},
      {"table_length", diagram(0, "Lookup1D", {{"breakpoints", {0, 1, 2}}, {"table", {1, 2}}}), 2,
       {"block 'blk' (Lookup1D)", "parameter 'table'", "has 2 elements but 'breakpoints' has 3"}},
      {"fcn_u7_on_three", diagram(Json::array({1, 2, 3}), "Fcn", {{"expression", "u1 + u7"}}), 2,
       {"block 'blk' (Fcn)", "port 'in'", "'src.out'", "has 3 elements", "uses u7", "u1..u3"}},
      {"fcn_matlab_index", diagram(Json::array({1, 2}), "Fcn", {{"expression", "u(1) + u(2)"}}), 2,
       {"bad.json:", "block 'blk' (Fcn)", "parameter 'expression'", "'u(1)' is MATLAB's indexing",
        "write u1 for MATLAB's u(1)"}},
      {"fcn_syntax_error", diagram(1, "Fcn", {{"expression", "2*(u1 + 1"}}), 2,
       {"block 'blk' (Fcn)", "parameter 'expression'", "syntax error", "position", "\"2*(u1 + 1\""}},
      {"fcn_unknown_function", diagram(1, "Fcn", {{"expression", "sqr(u1)"}}), 2,
       {"block 'blk' (Fcn)", "unknown function 'sqr' at position 1", "did you mean 'sqrt'?"}},
      {"delay_length_zero", diagram(1, "Delay", {{"length", 0}}), 2,
       {"block 'blk' (Delay)", "parameter 'length'", "at least one hit"}},
      {"transport_delay_below_dt", diagram(1, "TransportDelay", {{"delay", 0.05}}), 2,
       {"block 'blk' (TransportDelay)", "'delay' is 0.05 s, shorter than the block's step T = 0.1 s"}},
      {"dead_zone_start_above_end", diagram(1, "DeadZone", {{"start", 1}, {"end", -1}}), 2,
       {"block 'blk' (DeadZone)", "parameter 'start'", "greater than 'end'", "swapped"}},
      {"relay_on_below_off", diagram(1, "Relay", {{"on_point", -1}, {"off_point", 1}}), 2,
       {"block 'blk' (Relay)", "parameter 'on_point'", "less than 'off_point'", "swapped"}},
      {"pulse_width_100",
       {{"blockrun", 1},
        {"simulation", {{"dt", 0.1}, {"t_final", 1}}},
        {"blocks",
         {{{"name", "p"}, {"type", "PulseGenerator"}, {"params", {{"pulse_width", 100}}}},
          {{"name", "log"}, {"type", "ToWorkspace"}}}},
        {"links", {{{"from", "p"}, {"to", "log"}}}}},
       2,
       {"block 'p' (PulseGenerator)", "parameter 'pulse_width'", "in (0, 100)"}},
      {"not_with_two_inputs", diagram(1, "LogicalOperator", {{"operator", "NOT"}, {"inputs", 2}}), 2,
       {"block 'blk' (LogicalOperator)", "parameter 'inputs'", "NOT takes exactly one input"}},
      {"quantizer_interval_zero", diagram(1, "Quantizer", {{"interval", 0}}), 2,
       {"block 'blk' (Quantizer)", "parameter 'interval'", "must be > 0"}},
      {"switch_unknown_criterion",
       {{"blockrun", 1},
        {"simulation", {{"dt", 0.1}, {"t_final", 1}}},
        {"blocks",
         {{{"name", "c"}, {"type", "Constant"}, {"params", {{"value", 1}}}},
          {{"name", "sw"}, {"type", "Switch"}, {"params", {{"criterion", "u2 >= treshold"}}}},
          {{"name", "log"}, {"type", "ToWorkspace"}}}},
        {"links", {{{"from", "c"}, {"to", {"sw.in1", "sw.in2", "sw.in3"}}}, {{"from", "sw"}, {"to", "log"}}}}},
       2,
       {"block 'sw' (Switch)", "parameter 'criterion'", "'u2 >= treshold' is not a choice",
        "did you mean 'u2 >= threshold'?"}},
      {"on_enable_without_enable", subsystem_diagram({{"on_enable", "reset"}}, false), 2,
       {"bad.json:", "block 'sub' (Subsystem)", "parameter 'on_enable'", "no \"enable\": true"}},
      {"on_enable_unknown", subsystem_diagram({{"enable", true}, {"on_enable", "rest"}}, true), 2,
       {"block 'sub' (Subsystem)", "parameter 'on_enable'", "'rest' is not a choice", "did you mean 'reset'?"}},
      {"enable_not_boolean", subsystem_diagram({{"enable", 1}}, true), 2,
       {"block 'sub' (Subsystem)", "parameter 'enable'", "expected true or false"}},
      {"enable_not_connected", subsystem_diagram({{"enable", true}}, false), 2,
       {"block 'sub' (Subsystem)", "port 'enable'", "input is not connected"}},
      {"enable_from_its_own_output", subsystem_diagram({{"enable", true}}, true, true), 2,
       {"block 'sub' (Subsystem)", "algebraic loop", "the enable port of 'sub' is fed by 'sub/y'"}},
      {"integrator_reset_unknown", integrator_diagram({{"reset", "rasing"}}, {"i.reset"}), 2,
       {"block 'i' (Integrator)", "parameter 'reset'", "'rasing' is not a choice", "did you mean 'rising'?"}},
      {"integrator_initial_source_unknown", integrator_diagram({{"initial_source", "externel"}}, {"i.x0"}), 2,
       {"block 'i' (Integrator)", "parameter 'initial_source'", "did you mean 'external'?"}},
      {"integrator_x0_without_external", integrator_diagram(Json::object(), {"i.x0"}), 2,
       {"block 'i' (Integrator)", "port 'x0'", "the block has no input 'x0' with its params as written",
        "\"initial_source\": \"external\" gives the Integrator an input x0"}},
      {"integrator_reset_input_without_reset", integrator_diagram(Json::object(), {"i.reset"}), 2,
       {"block 'i' (Integrator)", "port 'reset'", "\"reset\": \"rising\" (or falling, either, level)"}},
      {"integrator_state_without_state_port", integrator_diagram(Json::object(), {}, true), 2,
       {"block 'i' (Integrator)", "port 'state'", "the block has no output 'state'", "\"state_port\": true"}},
      {"integrator_external_x0_not_connected", integrator_diagram({{"initial_source", "external"}}, {}), 2,
       {"block 'i' (Integrator)", "port 'x0'", "input is not connected", "\"to\": \"i.x0\""}},
      {"integrator_reset_not_connected", integrator_diagram({{"reset", "falling"}}, {}), 2,
       {"block 'i' (Integrator)", "port 'reset'", "input is not connected", "\"to\": \"i.reset\""}},
      {"integrator_initial_with_external", integrator_diagram({{"initial_source", "external"}, {"initial", 1}}, {"i.x0"}), 2,
       {"block 'i' (Integrator)", "parameter 'initial'", "the initial state is the input x0", "remove 'initial'"}},
      {"fcn_not_finite_at_run_time",
       {{"blockrun", 1},
        {"simulation", {{"dt", 0.1}, {"t_final", 1}}},
        {"blocks",
         {{{"name", "clk"}, {"type", "Clock"}},
          {{"name", "f"}, {"type", "Fcn"}, {"params", {{"expression", "1/(u1 - 0.5)"}}}},
          {{"name", "log"}, {"type", "ToWorkspace"}}}},
        {"links", {{{"from", "clk"}, {"to", "f"}}, {{"from", "f"}, {"to", "log"}}}}},
       1,
       {"block 'f' (Fcn)", "\"1/(u1 - 0.5)\" gave +inf", "step 5", "t = 0.5"}},
  };
  return cases;
}

class CommonBlocksBadInput : public ::testing::TestWithParam<Case> {};

TEST_P(CommonBlocksBadInput, IsRefusedNamingTheCulprit) {
  const Case& c = GetParam();
  const Outcome o = run(c.diagram);
  EXPECT_EQ(o.status, c.status) << o.err;
  for (const auto& s : c.expected) EXPECT_NE(o.err.find(s), std::string::npos) << "expected '" << s << "' in: " << o.err;
  // (a run that fails, exit 1, says so instead)
  EXPECT_EQ(o.err.rfind(c.status == 1 ? "blockrun: run failed: " : "blockrun: error: ", 0), 0u) << o.err;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, CommonBlocksBadInput, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

}  // namespace

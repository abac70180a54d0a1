// The refusals a new user meets first, said so that the fix is plain: parameters that cannot be
// resolved (whether used or not), Simulink's sample times, ports beyond a count a parameter sets,
// near names.
#include <gtest/gtest.h>

#include <string>

#include "tests/engine/engine_helpers.hpp"

using namespace blockrun;
using namespace blockrun::testing;

namespace {

// c -> log, with the given top-level parameters, none of them used by a block.
std::string with_unused_parameters(const std::string& parameters) {
  return "{\"blockrun\": 1, \"simulation\": {\"dt\": 0.1, \"t_final\": 1},\n"
         "\"parameters\": {\n" + parameters + "},\n"
         "\"blocks\": [{\"name\": \"c\", \"type\": \"Constant\", \"params\": {\"value\": 1}},\n"
         "           {\"name\": \"log\", \"type\": \"ToWorkspace\"}],\n"
         "\"links\": [{\"from\": \"c\", \"to\": \"log\"}]}";
}

}  // namespace

TEST(UnusedParameters, ACycleIsRefusedAtItsFirstParameterNamingTheCycle) {
  const Error e = expect_error([] { compile_text(with_unused_parameters("\"K\": 2,\n\"a\": \"$b\",\n\"b\": \"2*$a\"")); });
  const std::string what = e.what();
  EXPECT_NE(what.find("parameter 'a': is defined in terms of itself: a -> b -> a"), std::string::npos) << what;
  EXPECT_EQ(e.where().file, "test.json") << what;
  EXPECT_EQ(e.where().line, 4) << what;  // where "a" is written
  EXPECT_EQ(e.where().field, "parameter 'a'") << what;
}

TEST(UnusedParameters, AParameterDefinedFromItselfIsRefused) {
  const Error e = expect_error([] { compile_text(with_unused_parameters("\"K\": 2,\n\"a\": \"$a\"")); });
  EXPECT_NE(std::string(e.what()).find("a -> a"), std::string::npos) << e.what();
  EXPECT_EQ(e.where().line, 4) << e.what();
}

TEST(UnusedParameters, AReferenceToAMissingNameIsRefusedWithTheNearName) {
  const Error e = expect_error([] { compile_text(with_unused_parameters("\"Kp\": 2,\n\"Ki\": \"$Kpp\"")); });
  const std::string what = e.what();
  EXPECT_NE(what.find("unknown parameter '$Kpp'"), std::string::npos) << what;
  EXPECT_NE(what.find("did you mean 'Kp'?"), std::string::npos) << what;
  EXPECT_EQ(e.where().line, 4) << what;
  EXPECT_EQ(e.where().field, "parameter 'Ki'") << what;
}

TEST(UnusedParameters, InASubsystemTooUnlessTheParentPassesAValue) {
  // The inner diagram's `k` names a parameter it lacks: refused, though no block uses k ...
  const auto text = [](const std::string& passed) {
    return diagram(R"({"name": "c", "type": "Constant", "params": {"value": 1}},
           {"name": "sub", "type": "Subsystem", "params": {)" + passed + R"("diagram": {
              "parameters": {"k": "$missing"},
              "blocks": [{"name": "u", "type": "Inport"}, {"name": "y", "type": "Outport"}],
              "links": [{"from": "u", "to": "y"}]}}},
           {"name": "log", "type": "ToWorkspace"})",
                   R"({"from": "c", "to": "sub"}, {"from": "sub", "to": "log"})");
  };
  const Error e = expect_error([&] { compile_text(text("")); });
  EXPECT_NE(std::string(e.what()).find("unknown parameter '$missing'"), std::string::npos) << e.what();
  EXPECT_EQ(e.where().field, "parameter 'k'") << e.what();
  // ... and accepted when the Subsystem passes k a value, which replaces the declaration.
  EXPECT_NO_THROW(compile_text(text(R"("parameters": {"k": 3}, )")));
}

TEST(UnusedParameters, StringsAndValuesThatResolveAreAccepted) {
  EXPECT_NO_THROW(compile_text(
      with_unused_parameters("\"a1\": \"0.5\", \"a2\": \"2*$a1\", \"q\": [1, \"$a1\"], \"m\": \"trapezoidal\"")));
}

namespace {

// A Clock with the given sample_time, logged.
Error sample_time_refusal(const std::string& sample_time) {
  return expect_error([&] {
    compile_text(diagram(R"({"name": "clk", "type": "Clock", "sample_time": )" + sample_time + R"(},
                            {"name": "log", "type": "ToWorkspace"})",
                         R"({"from": "clk", "to": "log"})", R"({"dt": 0.01, "t_final": 1})",
                         R"("parameters": {"Ts": -1})"));
  });
}

}  // namespace

TEST(SimulinkSampleTimes, MinusOneIsInheritedAndHereOneLeavesSampleTimeOut) {
  for (const std::string written : {"-1", "[-1, 0]", "\"$Ts\""}) {
    const Error e = sample_time_refusal(written);
    EXPECT_NE(e.message().find("sample_time -1 is Simulink's \"inherited\""), std::string::npos) << e.what();
    EXPECT_NE(e.hint().find("leave \"sample_time\" out"), std::string::npos) << e.what();
    EXPECT_NE(e.hint().find("base rate dt"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().block, "clk") << e.what();
    EXPECT_EQ(e.where().line, 1) << e.what();
  }
}

TEST(SimulinkSampleTimes, ZeroIsContinuousAndInfConstant) {
  const Error zero = sample_time_refusal("0");
  EXPECT_NE(zero.message().find("sample_time 0 is Simulink's \"continuous\""), std::string::npos) << zero.what();
  EXPECT_NE(zero.message().find("continuous-rate when it has no sample_time and the solver is a continuous one"),
            std::string::npos)
      << zero.what();
  EXPECT_NE(zero.hint().find("continuous-rate under a continuous solver"), std::string::npos) << zero.what();
  const Error inf = sample_time_refusal("\"inf\"");
  EXPECT_NE(inf.message().find("sample_time inf is Simulink's \"constant\""), std::string::npos) << inf.what();
  // Other periods below one step keep their own refusal.
  EXPECT_NE(sample_time_refusal("-0.5").message().find("must be > 0"), std::string::npos);
}

namespace {

// The refusal of a diagram where `source` feeds the block `type` with `params` at each of the
// input ports `to` (and, when `from` is given, that output of it feeds a log).
Error link_refusal(const std::string& type, const std::string& params, const std::string& to,
                   const std::string& from = "blk") {
  return expect_error([&] {
    compile_text(diagram(R"({"name": "c", "type": "Constant", "params": {"value": [1, 2, 3, 4]}},
                            {"name": "blk", "type": ")" + type + R"(", "params": )" + params + R"(},
                            {"name": "log", "type": "ToWorkspace"})",
                         R"({"from": "c", "to": )" + to + R"(}, {"from": ")" + from + R"(", "to": "log"})"));
  });
}

}  // namespace

TEST(PortCounts, ASumFedOneInputTooManyPointsAtSigns) {
  const Error e = link_refusal("Sum", R"({"signs": "++"})", R"(["blk.in1", "blk.in2", "blk.in3"])");
  EXPECT_EQ(e.message(), "Sum 'blk' has 2 inputs (signs: \"++\")") << e.what();
  EXPECT_EQ(e.hint(), "add a '+' or '-' to `signs` for a third input") << e.what();
  EXPECT_EQ(e.where().port, "in3") << e.what();
  EXPECT_EQ(e.where().block, "blk") << e.what();
  // By number, and more than one beyond.
  EXPECT_EQ(link_refusal("Sum", R"({"signs": "+-"})", R"(["blk.1", "blk.2", "blk.3"])").hint(),
            "add a '+' or '-' to `signs` for a third input");
  EXPECT_EQ(link_refusal("Sum", R"({"signs": "+-"})", R"(["blk.in1", "blk.in2", "blk.in5"])").hint(),
            "add a '+' or '-' to `signs` for each input up to the fifth input");
  // A name that is no port's is still a typo of the nearest.
  EXPECT_EQ(link_refusal("Sum", R"({"signs": "+-"})", R"(["blk.in1", "blk.inn2"])").hint(), "did you mean 'in2'?");
}

TEST(PortCounts, EveryBlockWhoseCountAParameterSetsNamesIt) {
  const Error product = link_refusal("Product", R"({"ops": "*/"})", R"(["blk.in1", "blk.in2", "blk.in3"])");
  EXPECT_EQ(product.message(), "Product 'blk' has 2 inputs (ops: \"*/\")") << product.what();
  EXPECT_EQ(product.hint(), "add a '*' or '/' to `ops` for a third input");
  const Error mux = link_refusal("Mux", "{}", R"(["blk.in1", "blk.in2", "blk.3"])");
  EXPECT_EQ(mux.message(), "Mux 'blk' has 2 inputs (inputs: 2)") << mux.what();
  EXPECT_EQ(mux.hint(), "set `inputs` to 3 for a third input");
  const Error logic = link_refusal("LogicalOperator", "{}", R"(["blk.in1", "blk.in2", "blk.in3"])");
  EXPECT_EQ(logic.message(), "LogicalOperator 'blk' has 2 inputs (inputs: 2)") << logic.what();
  EXPECT_EQ(logic.hint(), "set `inputs` to 3 for a third input");
  const Error negation = link_refusal("LogicalOperator", R"({"operator": "NOT"})", R"(["blk.in1", "blk.in2"])");
  EXPECT_EQ(negation.message(), "LogicalOperator 'blk' has 1 input (operator: \"NOT\")") << negation.what();
  EXPECT_NE(negation.hint().find("choose an operator other than NOT"), std::string::npos) << negation.what();
  const Error min_max = link_refusal("MinMax", "{}", R"(["blk.in1", "blk.in2"])");
  EXPECT_EQ(min_max.message(), "MinMax 'blk' has 1 input (inputs: 1)") << min_max.what();
  EXPECT_EQ(min_max.hint(), "set `inputs` to 2 for a second input");
  const Error demux = link_refusal("Demux", "{}", R"("blk")", "blk.out3");
  EXPECT_EQ(demux.message(), "Demux 'blk' has 2 outputs (outputs: 2)") << demux.what();
  EXPECT_EQ(demux.hint(), "set `outputs` to 3 for a third output");
  EXPECT_EQ(demux.where().port, "out3");
  const Error widths = link_refusal("Demux", R"({"outputs": [3, 1]})", R"("blk")", "blk.out3");
  EXPECT_EQ(widths.message(), "Demux 'blk' has 2 outputs (outputs: [3, 1])") << widths.what();
  EXPECT_EQ(widths.hint(), "add a width to `outputs` for a third output");
}

TEST(NearNames, ASwapOfTwoNeighbouringLettersIsOneEditAndBeatsADroppedLetter) {
  EXPECT_EQ(edit_distance("ode54", "ode45"), 1u);
  EXPECT_EQ(edit_distance("Gian", "Gain"), 1u);
  EXPECT_EQ(edit_distance("ode54", "ode4"), 1u);
  // Both are one edit away; ode45 has all of the word's letters.
  EXPECT_EQ(nearest("ode54", {"auto", "discrete", "ode1", "ode2", "ode4", "ode45", "cvode"}), "ode45");
  EXPECT_EQ(nearest("ode3", {"ode1", "ode2", "ode4", "ode45"}), "ode1");  // a tie of equals: the first
  const Error e = expect_error([] {
    compile_text(diagram(R"({"name": "c", "type": "Constant"}, {"name": "log", "type": "ToWorkspace"})",
                         R"({"from": "c", "to": "log"})", R"({"dt": 0.1, "t_final": 1, "solver": "ode54"})"));
  });
  EXPECT_EQ(e.hint(), "did you mean 'ode45'?") << e.what();
}

TEST(RobotFiles, ARobotFilesUrdfIsFoundFromTheRobotFilesFolder) {
  TempDir dir;
  const std::string urdf = read_text(fs::path(BLOCKRUN_SOURCE_DIR) / "diagrams" / "robots" / "arm4.urdf");
  dir.write("robots/arm4.urdf", urdf);
  dir.write("robots/arm.json", R"({"urdf": "arm4.urdf", "gravity": [0, 0, -9.81]})");
  const fs::path top = dir.write("top.json", diagram(R"({"name": "c", "type": "Constant", "params": {"value": 1}}, {"name": "log", "type": "ToWorkspace"})",
                                                     R"({"from": "c", "to": "log"})", R"({"dt": 0.1, "t_final": 0.1})",
                                                     R"("robots": {"arm": "robots/arm.json"})"));
  const auto diagram_read = load_diagram(top.string(), test_registry());
  ASSERT_EQ(diagram_read->definitions.size(), 1u);
  EXPECT_EQ(diagram_read->definitions[0]->value["urdf"], (dir.path() / "robots" / "arm4.urdf").lexically_normal().string());
  try {
    compile(*diagram_read, test_registry());  // the robot is read and checked
  } catch (const Error& e) {
    ADD_FAILURE() << e.what();
  }
}

namespace {

// A registry with one type, Gain, and the other tools' names a test gives it.
Registry gain_only() {
  Registry registry;
  BlockInfo info("Gain", "math", "y = K u");
  info.make = [](const Params&) -> std::unique_ptr<Block> { return nullptr; };
  registry.add(std::move(info));
  return registry;
}

}  // namespace

TEST(AliasHints, AnotherToolsNameIsAnsweredWithWhatItIsHere) {
  Registry registry = gain_only();
  registry.add_alias_hint("Simulink", "Unary Minus", "Gain", "with \"gain\": -1");
  registry.add_alias_hint("bdsim", "GAIN", "Gain");
  registry.add_alias_hint("Simulink", "MATLAB Function", "", "a Fcn evaluates an expression");
  registry.add_alias_hint("bdsim", "WAVE", "Sine");  // a type this registry lacks
  EXPECT_EQ(registry.unknown_type_hint("Unary Minus"), "Simulink's 'Unary Minus' is blockrun's Gain, with \"gain\": -1");
  EXPECT_EQ(registry.unknown_type_hint("GAIN"), "bdsim's GAIN is blockrun's Gain");
  EXPECT_EQ(registry.unknown_type_hint("MATLAB Function"),
            "Simulink's 'MATLAB Function' has no equivalent in blockrun: a Fcn evaluates an expression");
  // Written another way: case, spaces, '-' and '_' do not count.
  EXPECT_EQ(registry.unknown_type_hint("unary-minus"), registry.unknown_type_hint("Unary Minus"));
  EXPECT_EQ(registry.unknown_type_hint("matlab_function"), registry.unknown_type_hint("MATLAB Function"));
  // Neither an alias nor near one: the near type names, as before.
  EXPECT_EQ(registry.unknown_type_hint("Gian"), "did you mean 'Gain'?");
  EXPECT_EQ(registry.unknown_type_hint("WAVE"), "expected one of: Gain");
  // Registry::get says the same.
  const Error e = expect_error([&] { registry.get("Unary Minus"); });
  EXPECT_EQ(e.message(), "unknown block type 'Unary Minus'");
  EXPECT_EQ(e.hint(), "Simulink's 'Unary Minus' is blockrun's Gain, with \"gain\": -1");
}

TEST(AliasHints, ANameGivenTwiceOrThatIsATypeIsRefused) {
  Registry registry = gain_only();
  registry.add_alias_hint("bdsim", "GAIN", "Gain");
  EXPECT_THROW(registry.add_alias_hint("bdsim", "GAIN", "Gain"), Error);
  EXPECT_THROW(registry.add_alias_hint("Simulink", "Gain", "Gain"), Error);
  EXPECT_THROW(registry.add_alias_hint("", "X", "Gain"), Error);
}

TEST(AliasHints, TheLoaderAnswersAnUnknownTypeWithTheAlias) {
  const Error e = expect_error([] {
    compile_text(diagram(R"({"name": "c", "type": "Constant", "params": {"value": 1}},
                            {"name": "h", "type": "Zero-Order Hold"}, {"name": "log", "type": "ToWorkspace"})",
                         R"({"from": "c", "to": "h"}, {"from": "h", "to": "log"})"));
  });
  EXPECT_EQ(e.message(), "unknown block type 'Zero-Order Hold'") << e.what();
  EXPECT_EQ(e.hint(), "Simulink's 'Zero-Order Hold' is blockrun's ZeroOrderHold") << e.what();
  EXPECT_EQ(e.where().block, "h");
}

TEST(SubsystemDiagram, ASubsystemWithoutOneIsRefusedAtItsParams) {
  // params without "diagram" (the loader looks for an inline one there before it refuses).
  const Error e = expect_error([] {
    compile_text(diagram(R"({"name": "sub", "type": "Subsystem", "params": {"parameters": {}}})", ""));
  });
  const std::string what = e.what();
  EXPECT_NE(what.find("missing parameter 'diagram' (a path or an inline diagram object)"), std::string::npos) << what;
  EXPECT_EQ(e.where().block, "sub") << what;
  EXPECT_EQ(e.where().line, 1) << what;
  EXPECT_GT(e.where().column, 1) << what;
}

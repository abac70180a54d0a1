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

// Fcn (docs/diagram-format.md#48-simulinks-common-blocks): the language's functions against <cmath> and hand-worked values, u1..un bound to
// the input (column-major), t, $NAME, comparisons, and the refusals: unknown names and functions
// with their position, syntax errors, u7 on a 6-element input, a non-finite result at run time.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/compile/parameter_scope.hpp"
#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;
using namespace blockrun::test;

namespace {
double fcn(const std::string& expression, const Eigen::MatrixXd& u) {
  BlockHarness h(registry(), "Fcn", {{"expression", expression}}, {Size::of(u)});
  h.set_input(0, u);
  return h.output()(0);
}
}  // namespace

TEST(Fcn, ArithmeticPrecedenceAndElementsColumnMajor) {
  Eigen::MatrixXd u(2, 2);
  u << 1, 3, 2, 4;  // column-major: u1 = 1, u2 = 2, u3 = 3, u4 = 4
  EXPECT_EQ(fcn("u1 + 2*u2^2 - u3/u4", u), 1 + 8 - 0.75);
  EXPECT_EQ(fcn("-u2^2", u), -4);  // as in muparser and MATLAB: -(u2^2)
  EXPECT_EQ(fcn("(u1 + u2) * u3", u), 9);
}

TEST(Fcn, TheSpecsFunctions) {
  const Eigen::MatrixXd u = col({0.3, -1.7, 2.5});
  EXPECT_EQ(fcn("abs(u2)", u), 1.7);
  EXPECT_EQ(fcn("sqrt(u3)", u), std::sqrt(2.5));
  EXPECT_EQ(fcn("exp(u1)", u), std::exp(0.3));
  EXPECT_EQ(fcn("log(u3)", u), std::log(2.5));  // natural
  EXPECT_EQ(fcn("sin(u1) + cos(u1) + tan(u1)", u), std::sin(0.3) + std::cos(0.3) + std::tan(0.3));
  EXPECT_EQ(fcn("asin(u1) + acos(u1) + atan(u2)", u), std::asin(0.3) + std::acos(0.3) + std::atan(-1.7));
  EXPECT_EQ(fcn("atan2(u2, u1)", u), std::atan2(-1.7, 0.3));
  EXPECT_EQ(fcn("atan2(1, -1)", u), 3 * std::numbers::pi / 4);
  EXPECT_EQ(fcn("sinh(u1) + cosh(u1) + tanh(u1)", u), std::sinh(0.3) + std::cosh(0.3) + std::tanh(0.3));
  EXPECT_EQ(fcn("min(u1, u2) + 10*max(u1, u3)", u), -1.7 + 25);
  EXPECT_EQ(fcn("sign(u2) + 10*sign(u1) + 100*sign(0)", u), 9);
  EXPECT_EQ(fcn("floor(u2) + 10*ceil(u2)", u), -2 + 10 * -1);
  EXPECT_EQ(fcn("pi", u), std::numbers::pi);
}

TEST(Fcn, RoundHalvesAwayFromZero) {
  const Eigen::MatrixXd u = col({2.5, -2.5, 0.5, -0.5, 2.4999});
  EXPECT_EQ(fcn("round(u1)", u), 3);
  EXPECT_EQ(fcn("round(u2)", u), -3);
  EXPECT_EQ(fcn("round(u3)", u), 1);
  EXPECT_EQ(fcn("round(u4)", u), -1);
  EXPECT_EQ(fcn("round(u5)", u), 2);
}

TEST(Fcn, ComparisonsGiveOneOrZero) {
  const Eigen::MatrixXd u = col({1, 2});
  EXPECT_EQ(fcn("u1 < u2", u), 1);
  EXPECT_EQ(fcn("u1 <= u1", u), 1);
  EXPECT_EQ(fcn("u1 > u2", u), 0);
  EXPECT_EQ(fcn("u2 >= u1", u), 1);
  EXPECT_EQ(fcn("u1 == 1", u), 1);
  EXPECT_EQ(fcn("u1 != 1", u), 0);
  EXPECT_EQ(fcn("(u2 > 1.5)*10 + (u1 > 1.5)", u), 10);
}

TEST(Fcn, MatlabsTildeEqualsIsNotEqual) {
  const Eigen::MatrixXd u = col({1, 2});
  EXPECT_EQ(fcn("u1 ~= 1", u), 0);
  EXPECT_EQ(fcn("u1 ~= u2", u), 1);
  EXPECT_EQ(fcn("(u1 ~= 2)*10 + (u2 ~= 2)", u), 10);
  EXPECT_EQ(fcn("u1~=u1", u), 0);
  // A syntax error after it is still reported at its place in the expression as written.
  EXPECT_NE(text(refusal("Fcn", {{"expression", "u1 ~= *2"}}, {{1, 1}})).find("of \"u1 ~= *2\""), std::string::npos);
}

TEST(Fcn, RefusesMatlabsIndexingSayingWhichElementToWrite) {
  const Error e = refusal("Fcn", {{"expression", "2*u(1) + u(2)"}}, {{2, 1}});
  EXPECT_EQ(e.where().parameter, "expression") << text(e);
  EXPECT_NE(e.message().find("'u(1)' is MATLAB's indexing; here the input's elements are u1..un at position 3"),
            std::string::npos)
      << text(e);
  EXPECT_EQ(e.hint(), "write u1 for MATLAB's u(1)") << text(e);
  EXPECT_EQ(refusal("Fcn", {{"expression", "u( 12 )"}}, {{12, 1}}).hint(), "write u12 for MATLAB's u(12)");
  EXPECT_EQ(refusal("Fcn", {{"expression", "u(k)"}}, {{1, 1}}).hint(), "write u1, u2, ... for MATLAB's u(1), u(2), ...");
}

TEST(Fcn, TimeAndParametersAndSeveralExpressions) {
  ParameterScope scope;
  scope.declare("K", 3, {});
  scope.declare("w", "2*pi", {});
  BlockHarness h(registry(), "Fcn", {{"expressions", {"$K*u1", "sin($w*t)", "u2 - t", "$K + 0"}}}, {{2, 1}},
                 {.period = 0.125, .scope = &scope});
  EXPECT_EQ(h.output_size(), (Size{4, 1}));
  h.set_input(0, col({2, 5}));
  EXPECT_EQ(h.step(), col({6, 0, 5, 3}));  // t = 0
  h.set_input(0, col({-1, 5}));         // the new input is read in place, without a copy
  EXPECT_EQ(h.step(), col({-3, std::sin(2 * std::numbers::pi * 0.125), 4.875, 3}));
}

TEST(Fcn, RefusesAnUnknownVariableWithItsPosition) {
  const std::string m = text(refusal("Fcn", {{"expression", "u1 + x2*3"}}, {{2, 1}}));
  EXPECT_NE(m.find("parameter 'expression'"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown variable 'x2' at position 6 of \"u1 + x2*3\""), std::string::npos) << m;
  const std::string u = text(refusal("Fcn", {{"expression", "2*u"}}, {{1, 1}}));
  EXPECT_NE(u.find("unknown variable 'u' at position 3"), std::string::npos) << u;
  EXPECT_NE(u.find("a scalar input is u1"), std::string::npos) << u;
  EXPECT_NE(text(refusal("Fcn", {{"expression", "u0"}}, {{1, 1}})).find("unknown variable 'u0'"), std::string::npos);
}

TEST(Fcn, RefusesAnUnknownFunctionWithTheNearOne) {
  const std::string m = text(refusal("Fcn", {{"expression", "1 + sqr(u1)"}}, {{1, 1}}));
  EXPECT_NE(m.find("unknown function 'sqr' at position 5"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'sqrt'?"), std::string::npos) << m;
  // muparser's own functions that the format does not list are not part of the language.
  EXPECT_NE(text(refusal("Fcn", {{"expression", "ln(u1)"}}, {{1, 1}})).find("unknown function 'ln'"), std::string::npos);
  EXPECT_NE(text(refusal("Fcn", {{"expression", "_pi"}}, {{1, 1}})).find("unknown variable '_pi'"), std::string::npos);
}

TEST(Fcn, RefusesASyntaxErrorWithItsPosition) {
  const std::string m = text(refusal("Fcn", {{"expressions", {"u1", "2*(u1 + 1"}}}, {{1, 1}}));
  EXPECT_NE(m.find("parameter 'expressions'"), std::string::npos) << m;
  EXPECT_NE(m.find("syntax error"), std::string::npos) << m;
  EXPECT_NE(m.find("of \"2*(u1 + 1\" (element 2)"), std::string::npos) << m;
  EXPECT_NE(text(refusal("Fcn", {{"expression", "u1 +* 2"}}, {{1, 1}})).find("at position 5"), std::string::npos);
  EXPECT_NE(text(refusal("Fcn", {{"expression", "atan2(u1)"}}, {{1, 1}})).find("syntax error"), std::string::npos);
}

TEST(Fcn, RefusesAnElementBeyondTheInputWhenSizesAreKnown) {
  const std::string m = text(refusal("Fcn", {{"expression", "u1 + u7"}}, {{6, 1}}));
  EXPECT_NE(m.find("has 6 elements but the expression \"u1 + u7\" uses u7"), std::string::npos) << m;
  EXPECT_NE(m.find("u1..u6"), std::string::npos) << m;
  BlockHarness ok(registry(), "Fcn", {{"expression", "u1 + u7"}}, {{7, 1}});  // 7 are enough
}

TEST(Fcn, RefusesUnknownParametersAndBothOrNeitherExpression) {
  ParameterScope scope;
  scope.declare("gain", 3, {});
  const std::string m = text(refusal("Fcn", {{"expression", "$gian*u1"}}, {{1, 1}}, {.scope = &scope}));
  EXPECT_NE(m.find("unknown parameter '$gian' at position 1"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'gain'?"), std::string::npos) << m;
  EXPECT_NE(text(refusal("Fcn", Json::object(), {{1, 1}})).find("needs 'expression' or 'expressions'"), std::string::npos);
  EXPECT_NE(text(refusal("Fcn", {{"expression", "u1"}, {"expressions", {"u1"}}}, {{1, 1}})).find("both"),
            std::string::npos);
}

TEST(Fcn, ANonFiniteResultStopsTheRunNamingTheTime) {
  BlockHarness h(registry(), "Fcn", {{"expression", "1/u1"}}, {{1, 1}}, {.period = 0.5});
  h.set_input(0, scalar(2));
  EXPECT_EQ(h.step(), scalar(0.5));
  h.set_input(0, scalar(0));
  try {
    h.output();
    FAIL() << "not stopped";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), Error::Kind::RunFailed);
    const std::string m = e.what();
    EXPECT_NE(m.find("\"1/u1\" gave +inf"), std::string::npos) << m;
    EXPECT_NE(m.find("t = 0.5"), std::string::npos) << m;
  }
}

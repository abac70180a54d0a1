#include "blocks/math/sum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/blocks/common_test_support.hpp"

using namespace blockrun;

namespace {
using blockrun::test::registry;
std::string sum_refusal(const Json& params, std::vector<Size> sizes, Where* where = nullptr) {
  try {
    BlockHarness h(registry(), "Sum", params, std::move(sizes));
  } catch (const Error& e) {
    if (where) *where = e.where();
    return e.what();
  }
  return "(not refused)";
}
}  // namespace

TEST(Sum, DefaultSignsAddTwoInputs) {
  BlockHarness h(registry(), "Sum", Json::object(), {{2, 1}, {2, 1}});
  EXPECT_EQ(h.block().input_count(), 2);
  EXPECT_EQ(h.block().input_port(1).name, "in2");
  h.set_input(0, Eigen::Vector2d(1, 2));
  h.set_input(1, Eigen::Vector2d(10, -20));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::Vector2d(11, -18)));
}

TEST(Sum, SignsSubtractAndDeclareOneInputEach) {
  BlockHarness h(registry(), "Sum", {{"signs", "+-+"}}, {{3, 1}, {3, 1}, {3, 1}});
  ASSERT_EQ(h.block().input_count(), 3);
  EXPECT_EQ(h.block().input_port(2).name, "in3");
  h.set_input(0, Eigen::Vector3d(1, 2, 3));
  h.set_input(1, Eigen::Vector3d(0.5, 0.5, 4));
  h.set_input(2, Eigen::Vector3d(0, 10, 0));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::Vector3d(0.5, 11.5, -1)));
}

TEST(Sum, TwoInputsEverySignPatternOnAMatrix) {
  // Two inputs of one size take a one-pass path; each pattern worked by hand, -0 included:
  // a = [1 -2; 0.5 0], b = [4 8; 0.25 0].
  Eigen::MatrixXd a(2, 2), b(2, 2);
  a << 1, -2, 0.5, 0;
  b << 4, 8, 0.25, 0;
  const std::vector<std::pair<std::string, std::vector<double>>> cases = {
      {"++", {5, 0.75, 6, 0}}, {"+-", {-3, 0.25, -10, 0}}, {"-+", {3, -0.25, 10, 0}}, {"--", {-5, -0.75, -6, -0.0}}};
  for (const auto& [signs, column_major] : cases) {
    BlockHarness h(registry(), "Sum", {{"signs", signs}}, {{2, 2}, {2, 2}});
    h.set_input(0, a);
    h.set_input(1, b);
    const Eigen::MatrixXd y = h.output();
    for (int e = 0; e < 4; ++e) {
      EXPECT_EQ(y.data()[e], column_major[e]) << signs << " element " << e;
      EXPECT_EQ(std::signbit(y.data()[e]), std::signbit(column_major[e])) << signs << " element " << e;
    }
  }
}

TEST(Sum, ScalarBesideVectorIsExpanded) {
  BlockHarness h(registry(), "Sum", {{"signs", "-+-"}}, {{2, 1}, {1, 1}, {2, 1}});
  EXPECT_EQ(h.output_size(), (Size{2, 1}));
  h.set_input(0, Eigen::Vector2d(1, 2));
  h.set_input(1, Eigen::MatrixXd::Constant(1, 1, 10));
  h.set_input(2, Eigen::Vector2d(3, 4));
  EXPECT_EQ(h.output(), Eigen::MatrixXd(Eigen::Vector2d(6, 4)));  // -1+10-3, -2+10-4
}

TEST(Sum, LeadingScalarIsExpandedAndNegated) {
  BlockHarness h(registry(), "Sum", {{"signs", "-+"}}, {{1, 1}, {2, 2}});
  EXPECT_EQ(h.output_size(), (Size{2, 2}));
  h.set_input(0, Eigen::MatrixXd::Constant(1, 1, 1));
  Eigen::MatrixXd m(2, 2);
  m << 1, 2, 3, 4;
  h.set_input(1, m);
  Eigen::MatrixXd expected(2, 2);
  expected << 0, 1, 2, 3;
  EXPECT_EQ(h.output(), expected);
}

TEST(Sum, AllScalarsGiveAScalar) {
  BlockHarness h(registry(), "Sum", {{"signs", "+-"}}, {{1, 1}, {1, 1}});
  EXPECT_EQ(h.output_size(), (Size{1, 1}));
  h.set_input(0, Eigen::MatrixXd::Constant(1, 1, 3));
  h.set_input(1, Eigen::MatrixXd::Constant(1, 1, 5));
  EXPECT_EQ(h.output()(0, 0), -2);
}

TEST(Sum, SingleInputSumsItsElements) {
  BlockHarness plus(registry(), "Sum", {{"signs", "+"}}, {{2, 2}});
  EXPECT_EQ(plus.output_size(), (Size{1, 1}));
  EXPECT_EQ(plus.block().input_port(0).name, "in1");
  Eigen::MatrixXd m(2, 2);
  m << 1, 2, 3, 4.5;
  plus.set_input(0, m);
  EXPECT_EQ(plus.output()(0, 0), 10.5);

  BlockHarness minus(registry(), "Sum", {{"signs", "-"}}, {{3, 1}});
  minus.set_input(0, Eigen::Vector3d(1, -2, 7));
  EXPECT_EQ(minus.output_size(), (Size{1, 1}));
  EXPECT_EQ(minus.output()(0, 0), -6);
}

TEST(Sum, SizeMismatchNamesBothPortsAndSizes) {
  Where where;
  const std::string what = sum_refusal({{"signs", "++"}}, {{3, 1}, {2, 1}}, &where);
  EXPECT_EQ(where.port, "in2") << what;
  EXPECT_NE(what.find("2x1"), std::string::npos) << what;
  EXPECT_NE(what.find("3x1"), std::string::npos) << what;
  EXPECT_NE(what.find("in1"), std::string::npos) << what;
  EXPECT_NE(what.find("'test.in1'"), std::string::npos) << what;  // the other input's source
}

TEST(Sum, BadSignsAreRefusedWithWhatWasMeant) {
  Where where;
  std::string what = sum_refusal({{"signs", "+*"}}, {{1, 1}, {1, 1}}, &where);
  EXPECT_EQ(where.parameter, "signs") << what;
  EXPECT_NE(what.find("'*'"), std::string::npos) << what;
  EXPECT_NE(what.find("Product"), std::string::npos) << what;

  what = sum_refusal({{"signs", "3"}}, {{1, 1}});
  EXPECT_NE(what.find("\"+++\""), std::string::npos) << what;

  what = sum_refusal({{"signs", "|+-"}}, {{1, 1}});
  EXPECT_NE(what.find("\"+-\""), std::string::npos) << what;

  what = sum_refusal({{"signs", ""}}, {});
  EXPECT_NE(what.find("empty"), std::string::npos) << what;
}

TEST(Sum, TwoInputsOfEveryCountAndSignPattern) {
  // The pair's loop is chosen with the sizes (written out for 1 and 4 elements, general
  // otherwise): each count and sign pattern gives (+-a) + (+-b) element by element, -0 included.
  for (int count = 1; count <= 8; ++count) {
    Eigen::VectorXd a(count), b(count);
    for (int e = 0; e < count; ++e) {
      a(e) = e == 0 ? 0.0 : 0.5 * e - 1.25;
      b(e) = e == 0 ? 0.0 : 1.0 / (e + 2);
    }
    for (const std::string signs : {"++", "+-", "-+", "--"}) {
      BlockHarness h(registry(), "Sum", {{"signs", signs}}, {{count, 1}, {count, 1}});
      h.set_input(0, a);
      h.set_input(1, b);
      const Eigen::MatrixXd y = h.output();
      ASSERT_EQ(y.size(), count);
      for (int e = 0; e < count; ++e) {
        const double left = signs[0] == '-' ? -a(e) : a(e);
        const double expected = signs[1] == '-' ? left - b(e) : left + b(e);
        EXPECT_EQ(y(e), expected) << signs << ", " << count << " elements, element " << e;
        EXPECT_EQ(std::signbit(y(e)), std::signbit(expected)) << signs << ", " << count << " elements, element " << e;
      }
    }
  }
}

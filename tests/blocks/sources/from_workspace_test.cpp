#include "blocks/sources/from_workspace.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "blocks/library.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/support/support.hpp"

using namespace blockrun;
namespace fs = std::filesystem;

namespace {

using blockrun::test::col;
using blockrun::test::expect_equal;

// Samples at t = 0, 1, 3 of two signals: a = 0, 2, 6 and b = 10, 20, 0.
Json inline_samples(const std::string& interpolation, const std::string& after_final) {
  return {{"time", {0, 1, 3}},
          {"data", {{0, 10}, {2, 20}, {6, 0}}},
          {"interpolation", interpolation},
          {"after_final", after_final}};
}

// The output at t (the block is called directly: t may go backwards).
Eigen::MatrixXd at(BlockHarness& h, double t) {
  h.block().output(blockrun::Step{0, t});
  return h.out();
}

// A CSV file in a fresh temporary folder, removed with the fixture.
class CsvFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("blockrun_from_workspace_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  // Builds the block on `text` and returns the refusal (fails the test if there is none).
  Error refusal(const std::string& text, Json params = Json::object()) {
    path_ = write("data.csv", text);
    params["file"] = path_;
    try {
      BlockHarness h(standard_registry(), "FromWorkspace", params, {});
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return Error("no refusal");
  }
  void expect_at(const Error& e, int line, int column) {
    EXPECT_EQ(e.where().file, path_) << e.what();
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().column, column) << e.what();
    EXPECT_EQ(e.where().block, "test") << e.what();
    EXPECT_EQ(e.where().type, "FromWorkspace") << e.what();
  }
  fs::path dir_;
  std::string path_;
};

}  // namespace

TEST(FromWorkspace, LinearInterpolatesBetweenSamples) {
  BlockHarness h(standard_registry(), "FromWorkspace", inline_samples("linear", "hold"), {}, 0.5);
  EXPECT_EQ(h.output_size(), (Size{2, 1}));
  const Eigen::MatrixXd expected[] = {col({0, 10}), col({1, 15}), col({2, 20}), col({3, 15}),
                                      col({4, 10}), col({5, 5}),  col({6, 0})};
  for (int k = 0; k < 7; ++k) expect_equal(h.step(), expected[k], "t=" + std::to_string(0.5 * k));
}

TEST(FromWorkspace, ZohHoldsTheLastSampleAtOrBeforeT) {
  BlockHarness h(standard_registry(), "FromWorkspace", inline_samples("zoh", "hold"), {}, 0.5);
  const Eigen::MatrixXd expected[] = {col({0, 10}), col({0, 10}), col({2, 20}), col({2, 20}),
                                      col({2, 20}), col({2, 20}), col({6, 0}),  col({6, 0})};
  for (int k = 0; k < 8; ++k) expect_equal(h.step(), expected[k], "t=" + std::to_string(0.5 * k));
}

TEST(FromWorkspace, AfterFinalHold) {
  BlockHarness h(standard_registry(), "FromWorkspace", inline_samples("linear", "hold"), {});
  expect_equal(at(h, 3.5), col({6, 0}), "t=3.5");
  expect_equal(at(h, 10), col({6, 0}), "t=10");
}

TEST(FromWorkspace, AfterFinalExtrapolateContinuesTheLastSegment) {
  BlockHarness h(standard_registry(), "FromWorkspace", inline_samples("linear", "extrapolate"), {});
  expect_equal(at(h, 3), col({6, 0}), "t=3");
  expect_equal(at(h, 3.5), col({7, -5}), "t=3.5");  // slope [2, -10] per second from (1, [2, 20])
  expect_equal(at(h, 5), col({10, -20}), "t=5");
}

TEST(FromWorkspace, AfterFinalExtrapolateWithZohHolds) {
  BlockHarness h(standard_registry(), "FromWorkspace", inline_samples("zoh", "extrapolate"), {});
  expect_equal(at(h, 5), col({6, 0}), "t=5");
}

TEST(FromWorkspace, AfterFinalZeroIsZeroOnlyAfterTheLastSample) {
  BlockHarness h(standard_registry(), "FromWorkspace", inline_samples("linear", "zero"), {});
  expect_equal(at(h, 3), col({6, 0}), "t=3: still the last sample");
  expect_equal(at(h, 3.5), col({0, 0}), "t=3.5");
}

TEST(FromWorkspace, BeforeTheFirstSampleIsTheFirstValue) {
  for (const char* interpolation : {"linear", "zoh"}) {
    BlockHarness h(standard_registry(), "FromWorkspace",
                   {{"time", {1, 2}}, {"data", {5, 7}}, {"interpolation", interpolation}}, {}, 0.5);
    EXPECT_EQ(h.output_size(), (Size{1, 1}));
    EXPECT_DOUBLE_EQ(h.step()(0, 0), 5) << interpolation << " t=0";
    EXPECT_DOUBLE_EQ(h.step()(0, 0), 5) << interpolation << " t=0.5";
    EXPECT_DOUBLE_EQ(h.step()(0, 0), 5) << interpolation << " t=1";
    EXPECT_DOUBLE_EQ(h.step()(0, 0), std::string(interpolation) == "zoh" ? 5 : 6) << interpolation << " t=1.5";
  }
}

TEST(FromWorkspace, TimeGoingBackFindsTheRightInterval) {
  BlockHarness h(standard_registry(), "FromWorkspace", inline_samples("linear", "hold"), {});
  expect_equal(at(h, 2.5), col({5, 5}), "t=2.5");
  expect_equal(at(h, 0.5), col({1, 15}), "t=0.5 after 2.5");
  expect_equal(at(h, 2), col({4, 10}), "t=2 after 0.5");
  expect_equal(at(h, 0.25), col({0.5, 12.5}), "t=0.25 after 2");
}

TEST(FromWorkspace, ManySamplesAreFollowedExactly) {
  // 1000 samples of v = 3t at t = 0.01 i, read at steps of 0.0037 (several per interval, sometimes
  // skipping one).
  Json time = Json::array(), data = Json::array();
  for (int i = 0; i < 1000; ++i) {
    time.push_back(0.01 * i);
    data.push_back(0.03 * i);
  }
  BlockHarness h(standard_registry(), "FromWorkspace", {{"time", time}, {"data", data}}, {}, 0.0037);
  for (int k = 0; k * 0.0037 < 9.99; ++k) {
    const double y = h.step()(0, 0);
    ASSERT_NEAR(y, 3 * (k * 0.0037), 1e-12) << "k=" << k;
  }
}

TEST(FromWorkspace, InlineTimeAndDataOfDifferentLengthsAreRefused) {
  try {
    BlockHarness h(standard_registry(), "FromWorkspace", {{"time", {0, 1, 2}}, {"data", {{1}, {2}}}}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "data");
  }
}

TEST(FromWorkspace, InlineTimeNotIncreasingIsRefused) {
  try {
    BlockHarness h(standard_registry(), "FromWorkspace", {{"time", {0, 1, 0.5}}, {"data", {1, 2, 3}}}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "time");
    EXPECT_NE(e.message().find("element 3"), std::string::npos) << e.what();
  }
}

// Two samples at one time are a jump (Simulink's From Workspace): time [0, 1, 1, 2], data
// [0, 1, 5, 6]. Linear: 0.5 at t = 0.5, the second sample 5 at t = 1, 5.5 at t = 1.5; zoh: 0 up to
// t = 1, 5 from it.
TEST(FromWorkspace, TwoSamplesAtOneTimeAreAJump) {
  const Json jump = {{"time", {0, 1, 1, 2}}, {"data", {0, 1, 5, 6}}};
  BlockHarness linear(standard_registry(), "FromWorkspace", jump, {}, 0.5);
  const double expected_linear[] = {0, 0.5, 5, 5.5, 6};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(linear.step()(0, 0), expected_linear[k]) << "linear, t = " << 0.5 * k;
  EXPECT_EQ(at(linear, 0.75)(0, 0), 0.75);  // the first sample is the value just before the jump
  EXPECT_EQ(at(linear, 1)(0, 0), 5);        // going back, still the second at t = 1
  Json held = jump;
  held["interpolation"] = "zoh";
  BlockHarness zoh(standard_registry(), "FromWorkspace", held, {}, 0.5);
  const double expected_zoh[] = {0, 0, 5, 5, 6};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(zoh.step()(0, 0), expected_zoh[k]) << "zoh, t = " << 0.5 * k;
}

TEST(FromWorkspace, AJumpAtTheFirstOrTheLastTime) {
  // At the first time: the first value before it, the second at it.
  BlockHarness first(standard_registry(), "FromWorkspace", {{"time", {0, 0, 1}}, {"data", {3, 5, 6}}}, {});
  EXPECT_EQ(at(first, -1)(0, 0), 3);
  EXPECT_EQ(at(first, 0)(0, 0), 5);
  EXPECT_EQ(at(first, 0.5)(0, 0), 5.5);
  // At the last time: the second from then on, also with extrapolate (no last segment after it).
  for (const char* after : {"hold", "extrapolate"}) {
    BlockHarness last(standard_registry(), "FromWorkspace",
                      {{"time", {0, 1, 1}}, {"data", {0, 1, 5}}, {"after_final", after}}, {});
    EXPECT_EQ(at(last, 0.5)(0, 0), 0.5) << after;
    EXPECT_EQ(at(last, 1)(0, 0), 5) << after;
    EXPECT_EQ(at(last, 2)(0, 0), 5) << after;
  }
  BlockHarness zero(standard_registry(), "FromWorkspace",
                    {{"time", {0, 1, 1}}, {"data", {0, 1, 5}}, {"after_final", "zero"}}, {});
  EXPECT_EQ(at(zero, 1)(0, 0), 5);
  EXPECT_EQ(at(zero, 1.5)(0, 0), 0);
}

TEST(FromWorkspace, ThreeInlineSamplesAtOneTimeAreRefused) {
  try {
    BlockHarness h(standard_registry(), "FromWorkspace", {{"time", {0, 1, 1, 1}}, {"data", {1, 2, 3, 4}}}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "time");
    EXPECT_EQ(e.message(), "has three samples at 1 (elements 2, 3 and 4)") << e.what();
    EXPECT_NE(e.hint().find("two samples at one time make a jump"), std::string::npos) << e.what();
  }
}

TEST(FromWorkspace, NoDataIsRefused) {
  EXPECT_THROW(BlockHarness(standard_registry(), "FromWorkspace", Json::object(), {}), Error);
  EXPECT_THROW(BlockHarness(standard_registry(), "FromWorkspace", {{"time", {0, 1}}}, {}), Error);
}

TEST_F(CsvFiles, ReadsTheColumnsAfterTime) {
  const std::string p = write("xy.csv", "t,x,y\n0,1,2\n1,3,6\n");
  BlockHarness h(standard_registry(), "FromWorkspace", {{"file", p}}, {}, 0.5);
  EXPECT_EQ(h.output_size(), (Size{2, 1}));
  expect_equal(h.step(), col({1, 2}), "t=0");
  expect_equal(h.step(), col({2, 4}), "t=0.5");
  expect_equal(h.step(), col({3, 6}), "t=1");
}

TEST_F(CsvFiles, ColumnsSelectAndOrder) {
  const std::string p = write("xyz.csv", "time, x, y, z\r\n0, 1, 2, 3\r\n2, 5, 6, +7\r\n\r\n");
  BlockHarness h(standard_registry(), "FromWorkspace", {{"file", p}, {"columns", {"z", "x"}}}, {}, 1.0);
  EXPECT_EQ(h.output_size(), (Size{2, 1}));
  expect_equal(h.step(), col({3, 1}), "t=0");
  expect_equal(h.step(), col({5, 3}), "t=1");
}

// RFC 4180 (docs/diagram-format.md#41-sources): a quoted name may hold a comma, a quoted number is
// a number; lines may end in a lone CR; a byte order mark may come before a blank first line.
TEST_F(CsvFiles, QuotedFieldsLoneCrAndAByteOrderMarkBeforeABlankLine) {
  const std::string quoted = write("q.csv", "t,\"x, measured\",y\n0,\"1.5\",2\n1,\"2.5\",4\n");
  BlockHarness h(standard_registry(), "FromWorkspace", {{"file", quoted}, {"columns", {"x, measured"}}}, {}, 1.0);
  EXPECT_EQ(h.output_size(), (Size{1, 1}));
  expect_equal(h.step(), col({1.5}), "t=0");
  expect_equal(h.step(), col({2.5}), "t=1");
  const std::string cr = write("cr.csv", "\xEF\xBB\xBF\rt,x\r0,1\r1,3\r");
  BlockHarness g(standard_registry(), "FromWorkspace", {{"file", cr}}, {}, 1.0);
  expect_equal(g.step(), col({1}), "t=0");
  expect_equal(g.step(), col({3}), "t=1");
}

TEST_F(CsvFiles, AQuoteInTheMiddleOfAFieldIsRefusedAtItsCharacter) {
  const Error e = refusal("t,x\n0,1\n1,2\"5\n");
  expect_at(e, 3, 4);
  EXPECT_EQ(e.message(), "a quote in the middle of a field") << e.what();
}

TEST_F(CsvFiles, UnknownColumnIsRefusedWithTheNearestName) {
  const Error e = refusal("t,x,y,phi\n0,1,2,3\n", {{"columns", {"x", "ph"}}});
  expect_at(e, 1, 0);
  EXPECT_EQ(e.where().parameter, "columns");
  EXPECT_NE(e.hint().find("'phi'"), std::string::npos) << e.what();
}

TEST_F(CsvFiles, RaggedRowIsRefusedAtItsFirstMissingField) {
  const Error e = refusal("t,x,y\n0,1,2\n1,3\n");
  expect_at(e, 3, 3);
}

TEST_F(CsvFiles, RowWithAnExtraFieldIsRefusedAtTheExtraField) {
  const Error e = refusal("t,x,y\n0,1,2\n1,3,4\n2,5,6,7\n");
  expect_at(e, 4, 4);
}

TEST_F(CsvFiles, NonNumberIsRefused) {
  const Error e = refusal("t,x,y\n0,1,2\n1,abc,4\n");
  expect_at(e, 3, 2);
  EXPECT_NE(e.message().find("abc"), std::string::npos) << e.what();
}

TEST_F(CsvFiles, NumberWithTrailingTextIsRefused) {
  const Error e = refusal("t,x\n0,1\n1,2.5m\n");
  expect_at(e, 3, 2);
}

TEST_F(CsvFiles, EmptyFieldIsRefused) {
  const Error e = refusal("t,x,y\n0,,2\n");
  expect_at(e, 2, 2);
}

TEST_F(CsvFiles, NanIsRefused) {
  const Error e = refusal("t,x,y\n0,1,nan\n1,2,3\n");
  expect_at(e, 2, 3);
}

TEST_F(CsvFiles, InfinityIsRefused) {
  const Error e = refusal("t,x\n0,1\n1,-inf\n");
  expect_at(e, 3, 2);
}

TEST_F(CsvFiles, TimeNotIncreasingIsRefused) {
  const Error e = refusal("t,x\n0,1\n1,2\n0.5,3\n");
  expect_at(e, 4, 1);
}

TEST_F(CsvFiles, TwoRowsAtOneTimeAreAJumpAndAThirdIsRefused) {
  const std::string p = write("jump.csv", "t,x\n0,0\n1,1\n1,5\n2,6\n");
  BlockHarness h(standard_registry(), "FromWorkspace", {{"file", p}}, {}, 0.5);
  const double expected[] = {0, 0.5, 5, 5.5, 6};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(h.step()(0, 0), expected[k]) << "t = " << 0.5 * k;
  const Error e = refusal("t,x\n0,1\n1,2\n1,3\n1,4\n2,5\n");
  expect_at(e, 5, 1);
  EXPECT_EQ(e.message(), "time 1 is the third row at that time") << e.what();
}

TEST_F(CsvFiles, EmptyFileIsRefused) {
  const Error e = refusal("");
  expect_at(e, 1, 1);
}

TEST_F(CsvFiles, HeaderWithoutRowsIsRefused) {
  const Error e = refusal("t,x\n");
  expect_at(e, 2, 1);
}

TEST_F(CsvFiles, MissingHeaderIsRefused) {
  const Error e = refusal("0,1\n1,2\n");
  expect_at(e, 1, 1);
}

TEST_F(CsvFiles, MissingFileIsRefusedAtTheParameter) {
  try {
    BlockHarness h(standard_registry(), "FromWorkspace", {{"file", (dir_ / "nowhere.csv").string()}}, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().parameter, "file");
  }
}

TEST_F(CsvFiles, FileTogetherWithInlineDataIsRefused) {
  const std::string p = write("a.csv", "t,x\n0,1\n");
  EXPECT_THROW(BlockHarness(standard_registry(), "FromWorkspace", {{"file", p}, {"time", {0}}, {"data", {1}}}, {}),
               Error);
}

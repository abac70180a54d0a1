// ToWorkspace logs (docs/diagram-format.md#44-sinks): the CSV's header, labels, matrix layout, 17 significant digits,
// decimation, and the same log as an Eigen matrix with and without --out.
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>

#include "engine/io/csv.hpp"
#include "tests/engine/engine_helpers.hpp"

namespace blockrun::testing {
namespace {

RunResult run_to(Simulator& sim, const fs::path& dir) {
  RunOptions options;
  options.out_dir = dir;
  return sim.run(options);
}

TEST(ToWorkspaceCsv, HeaderDefaultLabelsAndSeventeenDigits) {
  TempDir dir;
  Simulator sim(compile_text(diagram(
      R"({"name": "v", "type": "Constant", "params": {"value": [0.1, "1/3", -2e-7]}}, {"name": "pos", "type": "ToWorkspace"})",
      R"({"from": "v", "to": "pos"})", R"({"dt": 0.1, "t_final": 0.2})")));
  const RunResult r = run_to(sim, dir.path());
  ASSERT_TRUE(r.completed);
  ASSERT_EQ(r.files.size(), 1u);
  EXPECT_EQ(r.files[0], dir.path() / "pos.csv");
  const auto lines = read_lines(dir.path() / "pos.csv");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "t,pos_1,pos_2,pos_3");
  EXPECT_EQ(lines[1], "0,0.10000000000000001,0.33333333333333331,-1.9999999999999999e-07");
  EXPECT_EQ(lines[2].substr(0, lines[2].find(',')), "0.10000000000000001");
  EXPECT_EQ(lines[3].substr(0, lines[3].find(',')), "0.20000000000000001");
}

TEST(ToWorkspaceCsv, MatrixSignalRowByRow) {
  TempDir dir;
  Simulator sim(compile_text(diagram(
      R"({"name": "m", "type": "Constant", "params": {"value": [[1, 2, 3], [4, 5, 6]]}}, {"name": "J", "type": "ToWorkspace"})",
      R"({"from": "m", "to": "J"})", R"({"dt": 1, "t_final": 0})")));
  ASSERT_TRUE(run_to(sim, dir.path()).completed);
  const auto lines = read_lines(dir.path() / "J.csv");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "t,J_1_1,J_1_2,J_1_3,J_2_1,J_2_2,J_2_3");
  EXPECT_EQ(lines[1], "0,1,2,3,4,5,6");
  const Eigen::MatrixXd m = sim.log("J");
  ASSERT_EQ(m.cols(), 7);
  EXPECT_EQ(m(0, 4), 4.0);
}

TEST(ToWorkspaceCsv, GivenLabelsAndDecimation) {
  TempDir dir;
  Simulator sim(compile_text(diagram(
      R"({"name": "clk", "type": "Clock"}, {"name": "c", "type": "Constant", "params": {"value": 5}},
         {"name": "mx", "type": "Mux"},
         {"name": "log", "type": "ToWorkspace", "params": {"labels": ["time", "five"], "decimation": 3}})",
      R"({"from": "clk", "to": "mx.in1"}, {"from": "c", "to": "mx.in2"}, {"from": "mx", "to": "log"})",
      R"({"dt": 0.5, "t_final": 5})")));
  ASSERT_TRUE(run_to(sim, dir.path()).completed);
  const auto lines = read_lines(dir.path() / "log.csv");
  // k = 0..10, every 3rd: k = 0, 3, 6, 9.
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "t,time,five");
  EXPECT_EQ(lines[1], "0,0,5");
  EXPECT_EQ(lines[2], "1.5,1.5,5");
  EXPECT_EQ(lines[3], "3,3,5");
  EXPECT_EQ(lines[4], "4.5,4.5,5");
}

// A label with a comma (diagrams/control/pid_antiwindup.json's "y, clamped") is one field of the
// header, quoted, not two; a NaN is "nan" whatever its sign bit (x86's sqrt(-1) has it set).
TEST(ToWorkspaceCsv, LabelsWithCommasOrQuotesAreQuotedAndNanIsNan) {
  TempDir dir;
  Simulator sim(compile_text(diagram(
      R"({"name": "v", "type": "Constant", "params": {"value": [1, 2, 3]}},
         {"name": "minus_one", "type": "Constant", "params": {"value": -1}},
         {"name": "nan", "type": "MathFunction", "params": {"function": "sqrt"}},
         {"name": "mx", "type": "Mux", "params": {"inputs": 2}},
         {"name": "log", "type": "ToWorkspace", "params": {"labels": ["y, clamped", "say \"hi\"", "plain", "n"]}})",
      R"({"from": "v", "to": "mx.in1"}, {"from": "minus_one", "to": "nan"}, {"from": "nan", "to": "mx.in2"},
         {"from": "mx", "to": "log"})",
      R"({"dt": 1, "t_final": 0})")));
  ASSERT_TRUE(run_to(sim, dir.path()).completed);
  const auto lines = read_lines(dir.path() / "log.csv");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "t,\"y, clamped\",\"say \"\"hi\"\"\",plain,n");
  EXPECT_EQ(lines[1], "0,1,2,3,nan");
  EXPECT_EQ(split_csv_line(lines[0]).size(), 5u);
}

TEST(ToWorkspaceCsv, WrongNumberOfLabelsIsRefused) {
  const Error e = expect_error([] {
    compile_text(diagram(R"({"name": "v", "type": "Constant", "params": {"value": [1, 2]}},
                            {"name": "log", "type": "ToWorkspace", "params": {"labels": ["a"]}})",
                         R"({"from": "v", "to": "log"})"));
  });
  EXPECT_EQ(e.where().block, "log");
  EXPECT_NE(std::string(e.what()).find("labels"), std::string::npos) << e.what();
}

const std::string kTwoLogs = diagram(
    R"({"name": "clk", "type": "Clock"}, {"name": "s", "type": "Sine", "params": {"frequency": [1, 2]}},
       {"name": "a", "type": "ToWorkspace"}, {"name": "b", "type": "ToWorkspace", "params": {"decimation": 7}})",
    R"({"from": "s", "to": "a"}, {"from": "clk", "to": "b"})",
    R"({"dt": 0.01, "t_final": 1})");

TEST(LogMatrix, SameWithAndWithoutOut) {
  Simulator memory(compile_text(kTwoLogs));
  ASSERT_TRUE(memory.run().completed);
  const Eigen::MatrixXd a = memory.log("a");
  ASSERT_EQ(a.rows(), 101);
  ASSERT_EQ(a.cols(), 3);
  for (int k = 0; k <= 100; ++k) {
    EXPECT_EQ(a(k, 0), k * 0.01);
    EXPECT_DOUBLE_EQ(a(k, 1), std::sin(k * 0.01));
    EXPECT_DOUBLE_EQ(a(k, 2), std::sin(2 * (k * 0.01)));
  }
  EXPECT_EQ(memory.log("b").rows(), 15);  // k = 0, 7, ..., 98

  TempDir dir;
  Simulator file(compile_text(kTwoLogs));
  ASSERT_TRUE(run_to(file, dir.path()).completed);
  EXPECT_TRUE(fs::exists(dir.path() / "a.csv"));
  // Read back from the CSV: 17 digits make the round trip exact.
  EXPECT_EQ(file.log("a"), a);
  EXPECT_EQ(file.log("b"), memory.log("b"));

  // Both at once.
  TempDir dir2;
  Simulator both(compile_text(kTwoLogs));
  RunOptions options;
  options.out_dir = dir2.path();
  options.keep_logs_in_memory = true;
  ASSERT_TRUE(both.run(options).completed);
  EXPECT_EQ(both.log("a"), a);
  EXPECT_EQ(read_csv_log(dir2.path() / "a.csv"), a);
}

// A log cut short (or edited) is refused at the row, not read past the row's end.
TEST(LogMatrix, AReadBackRowOfTheWrongWidthIsRefusedAtItsLine) {
  TempDir dir;
  const fs::path file = dir.write("cut.csv", "t,a,b\n0,1,2\n0.5,3\n");
  try {
    read_csv_log(file);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.message(), "a row of 2 in a log of 3 columns");
    EXPECT_EQ(e.where().file, file.string());
    EXPECT_EQ(e.where().line, 3);
  }
  const Eigen::MatrixXd m = read_csv_log(dir.write("ok.csv", "t,a\n0,nan\n1,-inf\n"));
  ASSERT_EQ(m.rows(), 2);
  EXPECT_TRUE(std::isnan(m(0, 1)));
  EXPECT_EQ(m(1, 1), -std::numeric_limits<double>::infinity());
}

TEST(LogMatrix, UnknownLogNameSuggestsTheNearOne) {
  Simulator sim(compile_text(kTwoLogs));
  ASSERT_TRUE(sim.run().completed);
  const Error e = expect_error([&] { sim.log("aa"); });
  EXPECT_NE(std::string(e.what()).find("did you mean 'a'?"), std::string::npos) << e.what();
}

// The in-memory log: rows beyond the expected count still go in, and a LogBook cleared for the
// next run hands the old storage to the next log without its old rows.
TEST(LogBook, GrowsPastTheExpectedRowsAndReusesMemoryWithoutOldRows) {
  LogBook book;
  Log& first = book.open("a", {"u", "v"}, /*expected_rows=*/2, std::nullopt, true);
  const double rows[4][2] = {{1, 2}, {3, 4}, {5, 6}, {7, 8}};
  for (int k = 0; k < 4; ++k) first.append(0.5 * k, rows[k]);
  Eigen::MatrixXd expected(4, 3);
  expected << 0, 1, 2, 0.5, 3, 4, 1, 5, 6, 1.5, 7, 8;
  EXPECT_EQ(first.matrix(), expected);

  book.clear();
  EXPECT_EQ(book.find("a"), nullptr);
  Log& second = book.open("a", {"u", "v"}, 4, std::nullopt, true);
  EXPECT_EQ(second.rows(), 0);
  const double row[2] = {-1, -2};
  second.append(9, row);
  Eigen::MatrixXd one(1, 3);
  one << 9, -1, -2;
  EXPECT_EQ(second.matrix(), one);
}

// A log in memory only hands out the places of its rows (claim_row) while the memory set aside
// holds them; claimed and appended rows are one log in their order, and past the memory the
// claim says no until append() has grown it. A log on file is never claimed.
TEST(LogBook, ClaimedAndAppendedRowsAreOneLogInTheirOrder) {
  LogBook book;
  Log& log = book.open("a", {"u"}, /*expected_rows=*/2, std::nullopt, true);
  double* row = log.claim_row();
  ASSERT_NE(row, nullptr);
  row[0] = 0;
  row[1] = 10;
  const double second[1] = {11};
  log.append(1, second);
  EXPECT_EQ(log.claim_row(), nullptr);  // the two rows set aside are used
  EXPECT_EQ(log.rows(), 2);
  const double third[1] = {12};
  log.append(2, third);  // grows the memory: room for the 4th row
  row = log.claim_row();
  ASSERT_NE(row, nullptr);
  row[0] = 3;
  row[1] = 13;
  Eigen::MatrixXd expected(4, 2);
  expected << 0, 10, 1, 11, 2, 12, 3, 13;
  EXPECT_EQ(log.matrix(), expected);

  TempDir dir;
  EXPECT_EQ(book.open("f", {"u"}, 2, dir.path(), false).claim_row(), nullptr);
  EXPECT_EQ(book.open("g", {"u"}, 2, dir.path(), true).claim_row(), nullptr);  // on file and in memory
}

// ToWorkspace into memory: a column, a row vector and a matrix signal, decimated, as on file.
TEST(LogMatrix, VectorsAndMatricesInMemoryAsOnFile) {
  const std::string text = diagram(
      R"({"name": "clk", "type": "Clock"}, {"name": "g", "type": "Gain", "params": {"gain": [[1, 2, 3]]}},
         {"name": "m", "type": "Gain", "params": {"gain": [[1, 2], [3, 4]]}},
         {"name": "col", "type": "ToWorkspace"}, {"name": "row", "type": "ToWorkspace", "params": {"decimation": 2}},
         {"name": "mat", "type": "ToWorkspace"})",
      R"({"from": "clk", "to": ["g", "m"]}, {"from": "g", "to": "row"}, {"from": "m", "to": "mat"},
         {"from": "clk", "to": "col"})",
      R"({"dt": 0.5, "t_final": 2})");
  Simulator memory(compile_text(text));
  ASSERT_TRUE(memory.run().completed);
  const Eigen::MatrixXd row = memory.log("row");
  ASSERT_EQ(row.rows(), 3);  // k = 0, 2, 4
  ASSERT_EQ(row.cols(), 4);
  EXPECT_EQ(row.row(1), Eigen::RowVector4d(1, 1, 2, 3));
  const Eigen::MatrixXd mat = memory.log("mat");
  ASSERT_EQ(mat.rows(), 5);
  EXPECT_EQ(mat.row(4), (Eigen::Matrix<double, 1, 5>() << 2, 2, 4, 6, 8).finished());  // row by row
  EXPECT_EQ(memory.log("col").col(1), memory.log("col").col(0));

  TempDir dir;
  Simulator file(compile_text(text));
  ASSERT_TRUE(run_to(file, dir.path()).completed);
  for (const char* name : {"col", "row", "mat"}) EXPECT_EQ(file.log(name), memory.log(name)) << name;
}

// A log notes where its values first stop being finite: the row's time and the column.
TEST(LogBook, NotesTheFirstNonFiniteValue) {
  LogBook book;
  Log& log = book.open("a", {"u", "v"}, 4, std::nullopt, true);
  const double inf = std::numeric_limits<double>::infinity();
  const double rows[4][2] = {{1, 1e308}, {2, -inf}, {std::nan(""), inf}, {3, 4}};
  log.append(0, rows[0]);
  EXPECT_FALSE(log.first_non_finite());
  for (int k = 1; k < 4; ++k) log.append(0.5 * k, rows[k]);
  ASSERT_TRUE(log.first_non_finite());
  EXPECT_EQ(log.first_non_finite()->t, 0.5);
  EXPECT_EQ(log.first_non_finite()->column, 1u);  // v
  EXPECT_EQ(log.matrix()(1, 2), -inf);           // logged as it is
}

// Only inf and NaN count, whatever their sign, the largest finite numbers and the subnormals not,
// and in whichever chunk of the log's memory they first come (a row of 3 values, 2,000 rows).
TEST(LogBook, TheFirstNonFiniteValueIsFoundAmongTheLargestFiniteOnes) {
  const double inf = std::numeric_limits<double>::infinity(), largest = std::numeric_limits<double>::max();
  const double values[] = {-inf, inf, std::nan(""), -std::nan("")};
  for (const double bad : values)
    for (const long at : {0L, 700L, 1999L}) {
      LogBook book;
      Log& log = book.open("a", {"u", "v"}, 2000, std::nullopt, true);
      for (long k = 0; k < 2000; ++k) {
        const double row[2] = {k % 2 ? largest : -largest, k == at ? bad : std::numeric_limits<double>::denorm_min()};
        log.append(0.5 * static_cast<double>(k), row);
      }
      ASSERT_TRUE(log.first_non_finite()) << bad << " at row " << at;
      EXPECT_EQ(log.first_non_finite()->t, 0.5 * static_cast<double>(at));
      EXPECT_EQ(log.first_non_finite()->column, 1u);
    }
  LogBook book;
  Log& log = book.open("a", {"u"}, 2000, std::nullopt, true);
  for (long k = 0; k < 2000; ++k) {
    const double row[1] = {k % 2 ? largest : -std::numeric_limits<double>::min()};
    log.append(static_cast<double>(k), row);
  }
  EXPECT_FALSE(log.first_non_finite());
}

// A log only on file notes it as it writes the rows; its text says inf as it is.
TEST(LogBook, ALogOnFileOnlyNotesTheFirstNonFiniteValueToo) {
  blockrun::test::TempDir dir;
  LogBook book;
  Log& log = book.open("a", {"u", "v"}, 3, dir.path() / "a.csv", false);
  const double inf = std::numeric_limits<double>::infinity();
  const double rows[3][2] = {{1, 2}, {3, 4}, {inf, 5}};
  for (int k = 0; k < 3; ++k) log.append(0.25 * k, rows[k]);
  log.flush();
  ASSERT_TRUE(log.first_non_finite());
  EXPECT_EQ(log.first_non_finite()->t, 0.5);
  EXPECT_EQ(log.first_non_finite()->column, 0u);  // u
  EXPECT_FALSE(log.kept_in_memory());
}

// The logs of a run write their rows' text in pieces and share the last time's text: whatever the
// order they record in, each file holds every row as written alone, read back mid-run too.
TEST(LogBook, LogsOnFileWriteEveryRowsTextAsItsOwnWhicheverLogWroteTheSameTimeBefore) {
  blockrun::test::TempDir dir;
  LogBook book;
  Log& a = book.open("a", {"u"}, 0, dir.path(), false);
  Log& b = book.open("b", {"v", "w"}, 0, dir.path(), true);
  std::string expected_a = "t,u\n", expected_b = "t,v,w\n";
  const auto row_a = [&](double t, double u) {
    a.append(t, &u);
    expected_a += csv_number(t) + "," + csv_number(u) + "\n";
  };
  const auto row_b = [&](double t, double v, double w) {
    const double values[2] = {v, w};
    b.append(t, values);
    expected_b += csv_number(t) + "," + csv_number(v) + "," + csv_number(w) + "\n";
  };
  // The same time in both, one time in a alone, times equal as numbers but not as bits.
  row_a(0.1, 1);
  row_b(0.1, 2, 3);
  row_a(0.2, -0.0);
  row_b(0.30000000000000004, 0.0, 5e-324);
  row_a(0.30000000000000004, 1e300);
  row_a(0.0, 4);
  row_b(-0.0, 5, 6);
  row_b(-0.0, 7, 8);
  row_a(1e-7, 0.5);
  std::mt19937_64 random(3);  // many rows, more than a piece holds
  std::uniform_real_distribution<double> value(-1e6, 1e6);
  for (int k = 0; k < 5000; ++k) {
    const double t = 0.001 * k;
    if (random() % 3) row_a(t, value(random));
    if (random() % 3) row_b(t, value(random), value(random));
  }
  const Eigen::MatrixXd so_far = a.matrix();  // from the file: every row written so far
  EXPECT_EQ(so_far.rows(), a.rows());
  EXPECT_EQ(so_far(0, 0), 0.1);
  EXPECT_EQ(so_far(a.rows() - 1, 1), read_csv_log(dir.path() / "a.csv")(a.rows() - 1, 1));
  row_a(5, 1);
  book.close_all();
  EXPECT_EQ(read_text(dir.path() / "a.csv"), expected_a);
  EXPECT_EQ(read_text(dir.path() / "b.csv"), expected_b);
}

// x_{k+1} = 10 x_k from 1 overflows to inf at t = 309: the run completes, and says so once per log.
TEST(LogMatrix, ARunSaysFromWhenEachLogHoldsNonFiniteValues) {
  Simulator sim(compile_text(diagram(
      R"({"name": "x", "type": "UnitDelay", "params": {"initial": 1}}, {"name": "ten", "type": "Gain", "params": {"gain": 10}},
         {"name": "one", "type": "Constant", "params": {"value": 1}}, {"name": "mux", "type": "Mux", "params": {"inputs": 2}},
         {"name": "log_x", "type": "ToWorkspace", "params": {"labels": ["one", "x"]}}, {"name": "fine", "type": "ToWorkspace"})",
      R"({"from": "x", "to": ["ten", "mux.in2"]}, {"from": "ten", "to": "x"}, {"from": "one", "to": ["mux.in1", "fine"]},
         {"from": "mux", "to": "log_x"})",
      R"({"dt": 1, "t_final": 400})")));
  const RunResult r = sim.run();
  ASSERT_TRUE(r.completed);
  EXPECT_EQ(r.warnings, (std::vector<std::string>{"log_x: non-finite values from t = 309 on (first in column x)"}));
}

#if !defined(BLOCKRUN_SANITIZE) && !defined(__SANITIZE_ADDRESS__)  // ASan ends a process asking for petabytes
// An in-memory log larger than memory is refused with its size, not std::bad_alloc.
TEST(LogBook, ALogLargerThanMemoryIsRefusedWithItsSize) {
  LogBook book;
  const Error e = expect_error([&] { book.open("big", {"u", "v"}, 1000000000000000L, std::nullopt, true); });
  EXPECT_NE(e.message().find("the log 'big' needs 1000000000000000 rows x 3 columns, 24000000000000000 bytes"),
            std::string::npos) << e.what();
  EXPECT_NE(e.hint().find("decimation"), std::string::npos) << e.what();
}
#endif

// Numbers in messages and summaries: the shortest text that reads back, exponents only where
// the number is very large or small.
TEST(NumberText, ShortestTextThatReadsBackWrittenOutWherePeopleWriteItSo) {
  EXPECT_EQ(number_text(0.29), "0.29");  // printf's %.17g: 0.28999999999999998
  EXPECT_EQ(number_text(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(number_text(200000), "200000");  // not 2e+05
  EXPECT_EQ(number_text(1234.5678), "1234.5678");
  EXPECT_EQ(number_text(-0.001), "-0.001");
  EXPECT_EQ(number_text(0), "0");
  EXPECT_EQ(number_text(1e-6), "1e-06");
  EXPECT_EQ(number_text(1e20), "1e+20");
  EXPECT_EQ(number_text(123456789012345.67), "123456789012345.67");
  for (double x : {0.29, 1.0 / 3, 6.02214076e23, 5e-324, 1e15 - 0.125, 9.999e-5})
    EXPECT_EQ(std::strtod(number_text(x).c_str(), nullptr), x) << number_text(x);
}

// What a standard exception says, in words a user reads (no std:: names).
TEST(ExceptionText, SaysWhatRanOut) {
  EXPECT_EQ(exception_text(std::bad_alloc()), "out of memory");
  EXPECT_EQ(exception_text(Error("a blockrun message")), "a blockrun message");
  const std::filesystem::filesystem_error fs_error("cannot create directories", "out/x",
                                                   std::make_error_code(std::errc::permission_denied));
  EXPECT_EQ(exception_text(fs_error), "cannot create directories 'out/x': Permission denied");
  EXPECT_EQ(exception_text(std::length_error("vector::_M_default_append")), "a size beyond what memory can hold");
}

// Run twice, the same Simulator gives the same logs (the second run reuses the first's memory).
TEST(LogMatrix, SecondRunGivesTheSameLogs) {
  Simulator sim(compile_text(kTwoLogs));
  ASSERT_TRUE(sim.run().completed);
  const Eigen::MatrixXd a = sim.log("a"), b = sim.log("b");
  ASSERT_TRUE(sim.run().completed);
  EXPECT_EQ(sim.log("a"), a);
  EXPECT_EQ(sim.log("b"), b);
}

}  // namespace
}  // namespace blockrun::testing

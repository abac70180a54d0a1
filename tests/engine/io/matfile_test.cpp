// MAT-files: FromWorkspace reading files written here with matio itself (levels 5 and 7.3; SciPy's
// levels 5 and 7 are tests/engine/io/matfile_test.py's), against the same samples from a CSV file
// written with 17 significant digits; every bad input refused with the file, the variable and the
// row; ToWorkspace's MAT log read back with matio, field by field.
#include <gtest/gtest.h>
#include <matio.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "blockrun.hpp"
#include "engine/io/matfile.hpp"
#include "engine/testing/block_harness.hpp"
#include "tests/support/support.hpp"

using namespace blockrun;
namespace fs = std::filesystem;

namespace {

using blockrun::test::TempDir;

// ---- The test's own MAT-file writer: matio called directly, not through engine/io/matfile. ----

matvar_t* double_var(const char* name, const Eigen::MatrixXd& m) {
  std::size_t dims[2] = {static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(m.data()), 0);
}

matvar_t* int32_var(const char* name, int rows, int cols) {
  std::vector<std::int32_t> data(static_cast<std::size_t>(rows * cols), 7);
  std::size_t dims[2] = {static_cast<std::size_t>(rows), static_cast<std::size_t>(cols)};
  return Mat_VarCreate(name, MAT_C_INT32, MAT_T_INT32, 2, dims, data.data(), 0);
}

matvar_t* complex_var(const char* name, const Eigen::MatrixXd& re) {
  Eigen::MatrixXd im = Eigen::MatrixXd::Ones(re.rows(), re.cols());
  mat_complex_split_t split{const_cast<double*>(re.data()), im.data()};
  std::size_t dims[2] = {static_cast<std::size_t>(re.rows()), static_cast<std::size_t>(re.cols())};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &split, MAT_F_COMPLEX);
}

matvar_t* char_var(const char* name, const std::string& text) {
  std::size_t dims[2] = {1, text.size()};
  return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(text.data()), 0);
}

matvar_t* cube_var(const char* name) {
  std::vector<double> data(12, 1.0);
  std::size_t dims[3] = {2, 2, 3};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 3, dims, data.data(), 0);
}

// Simulink's structure with time: time, signals.values (and signals.dimensions), blockName.
matvar_t* structure_with_time(const char* name, const Eigen::MatrixXd& time, const Eigen::MatrixXd& values,
                              bool with_time = true) {
  std::size_t one[2] = {1, 1};
  const char* sf[] = {"values", "dimensions"};
  matvar_t* signals = Mat_VarCreateStruct("signals", 2, one, sf, 2);
  Mat_VarSetStructFieldByName(signals, "values", 0, double_var("values", values));
  Mat_VarSetStructFieldByName(signals, "dimensions", 0,
                              double_var("dimensions", Eigen::MatrixXd::Constant(1, 1, double(values.cols()))));
  const char* tf[] = {"time", "signals", "blockName"};
  matvar_t* s = Mat_VarCreateStruct(name, 2, one, tf, 3);
  Mat_VarSetStructFieldByName(s, "time", 0, double_var("time", with_time ? time : Eigen::MatrixXd(0, 0)));
  Mat_VarSetStructFieldByName(s, "signals", 0, signals);
  Mat_VarSetStructFieldByName(s, "blockName", 0, char_var("blockName", "model/To Workspace"));
  return s;
}

void write_mat(const fs::path& path, mat_ft level, std::vector<matvar_t*> vars) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, level);
  ASSERT_NE(mat, nullptr) << path;
  for (matvar_t* v : vars) {
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(Mat_VarWrite(mat, v, level == MAT_FT_MAT73 ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE), 0);
    Mat_VarFree(v);
  }
  Mat_Close(mat);
}

// The samples of the equivalence tests: 40 rows at uneven times, three signals of different scales.
Eigen::MatrixXd samples() {
  Eigen::MatrixXd m(40, 4);
  double t = 0.0;
  for (int i = 0; i < m.rows(); ++i) {
    m(i, 0) = t;
    m(i, 1) = std::sin(3.0 * t) + 0.1;
    m(i, 2) = 1e-3 * std::cos(2.0 * t);
    m(i, 3) = std::exp(t) / 3.0;
    t += 0.05 + 0.01 * (i % 3);
  }
  return m;
}

std::string number(double x) {
  char buffer[32];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::general, 17).ptr);
}

void write_csv(const fs::path& path, const Eigen::MatrixXd& m) {
  std::ofstream out(path);
  out << "t,a,b,c\n";
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    out << number(m(i, 0)) << "," << number(m(i, 1)) << "," << number(m(i, 2)) << "," << number(m(i, 3)) << "\n";
}

BlockHarness from_workspace(Json params) { return BlockHarness(standard_registry(), "FromWorkspace", params, {}); }

Eigen::MatrixXd at(BlockHarness& h, double t) {
  h.block().output(blockrun::Step{0, t});
  return h.out();
}

// Both blocks give the same bits at every sample, between samples, before the first and after the last.
void expect_same_playback(BlockHarness& mat, BlockHarness& csv, const Eigen::MatrixXd& m) {
  ASSERT_EQ(mat.output_size().rows, csv.output_size().rows);
  std::vector<double> times = {-1.0, m(m.rows() - 1, 0) + 0.5};
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    times.push_back(m(i, 0));
    if (i + 1 < m.rows()) times.push_back(0.3 * m(i, 0) + 0.7 * m(i + 1, 0));
  }
  for (double t : times) {
    const Eigen::MatrixXd a = at(mat, t), b = at(csv, t);
    for (Eigen::Index j = 0; j < a.size(); ++j) EXPECT_EQ(a(j), b(j)) << "t = " << t << ", output " << j;
  }
}

// The refusal of `params` (fails the test if the block is built).
Error refusal(Json params) {
  try {
    from_workspace(params);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << params.dump();
  return Error("no refusal");
}

bool has(const Error& e, const std::string& text) { return std::string(e.what()).find(text) != std::string::npos; }

}  // namespace

TEST(MatFileRead, Level73MatrixPlaysBackLikeTheCsv) {
  TempDir dir;
  const Eigen::MatrixXd m = samples();
  write_mat(dir / "traj.mat", MAT_FT_MAT73, {double_var("traj", m)});
  write_csv(dir / "traj.csv", m);
  EXPECT_EQ(matfile::Reader(dir / "traj.mat").level(), "7.3");
  BlockHarness mat = from_workspace({{"file", (dir / "traj.mat").string()}});
  BlockHarness csv = from_workspace({{"file", (dir / "traj.csv").string()}});
  EXPECT_EQ(mat.output_size().rows, 3);
  expect_same_playback(mat, csv, m);
}

TEST(MatFileRead, Level73StructureWithTimePlaysBackLikeTheCsv) {
  TempDir dir;
  const Eigen::MatrixXd m = samples();
  write_mat(dir / "s.mat", MAT_FT_MAT73,
            {structure_with_time("simout", m.col(0), m.rightCols(3)), double_var("other", Eigen::MatrixXd::Ones(2, 2))});
  write_csv(dir / "s.csv", m);
  BlockHarness mat = from_workspace({{"file", (dir / "s.mat").string()}, {"variable", "simout"}});
  BlockHarness csv = from_workspace({{"file", (dir / "s.csv").string()}});
  expect_same_playback(mat, csv, m);
}

TEST(MatFileRead, Level5ColumnsByNumberAmongTheDataColumns) {
  TempDir dir;
  const Eigen::MatrixXd m = samples();
  write_mat(dir / "traj.mat", MAT_FT_MAT5, {double_var("traj", m)});
  write_csv(dir / "traj.csv", m);
  EXPECT_EQ(matfile::Reader(dir / "traj.mat").level(), "5");
  BlockHarness mat = from_workspace({{"file", (dir / "traj.mat").string()}, {"columns", {3, 1}}, {"interpolation", "zoh"}});
  BlockHarness csv = from_workspace({{"file", (dir / "traj.csv").string()}, {"columns", {"c", "a"}}, {"interpolation", "zoh"}});
  EXPECT_EQ(mat.output_size().rows, 2);
  expect_same_playback(mat, csv, m);
  // Hand-checked: at t_1 the zoh output is (c_1, a_1).
  const Eigen::MatrixXd y = at(mat, m(1, 0));
  EXPECT_EQ(y(0), std::exp(m(1, 0)) / 3.0);
  EXPECT_EQ(y(1), std::sin(3.0 * m(1, 0)) + 0.1);
}

TEST(MatFileRead, StructureWithARowOfTimes) {
  TempDir dir;
  Eigen::MatrixXd time(1, 3), values(3, 1);
  time << 0, 1, 3;
  values << 0, 2, 6;
  write_mat(dir / "s.mat", MAT_FT_MAT5, {structure_with_time("s", time, values)});
  BlockHarness h = from_workspace({{"file", (dir / "s.mat").string()}});
  EXPECT_EQ(at(h, 0.5)(0), 1.0);
  EXPECT_EQ(at(h, 2.0)(0), 4.0);
}

// ---- Refusals ----

class MatRefusal : public ::testing::Test {
 protected:
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  TempDir dir_;
};

TEST_F(MatRefusal, NotAMatFile) {
  std::ofstream(dir_ / "data.mat") << "t,x\n0,1\n1,2\n";
  const Error e = refusal({{"file", file("data.mat")}});
  EXPECT_TRUE(has(e, "is not a MAT-file")) << e.what();
  EXPECT_EQ(e.where().file, file("data.mat"));
  EXPECT_EQ(e.where().parameter, "file");
  EXPECT_EQ(e.where().block, "test");
  EXPECT_TRUE(has(e, "should end in .csv")) << e.what();
}

TEST_F(MatRefusal, EmptyFile) {
  std::ofstream(dir_ / "empty.mat").flush();
  const Error e = refusal({{"file", file("empty.mat")}});
  EXPECT_TRUE(has(e, "is empty, not a MAT-file")) << e.what();
}

TEST_F(MatRefusal, MissingFile) {
  const Error e = refusal({{"file", file("none.mat")}});
  EXPECT_TRUE(has(e, "cannot open")) << e.what();
  EXPECT_EQ(e.where().parameter, "file");
}

TEST_F(MatRefusal, UnknownVariableWithTheNearName) {
  write_mat(dir_ / "t.mat", MAT_FT_MAT5, {double_var("traj", samples()), double_var("gains", Eigen::MatrixXd::Ones(1, 2))});
  const Error e = refusal({{"file", file("t.mat")}, {"variable", "trj"}});
  EXPECT_TRUE(has(e, "has no variable 'trj' (it holds: traj, gains)")) << e.what();
  EXPECT_TRUE(has(e, "did you mean 'traj'")) << e.what();
  EXPECT_EQ(e.where().parameter, "variable");
}

TEST_F(MatRefusal, SeveralVariablesAndNoneNamed) {
  write_mat(dir_ / "t.mat", MAT_FT_MAT5, {double_var("traj", samples()), double_var("gains", Eigen::MatrixXd::Ones(1, 2))});
  const Error e = refusal({{"file", file("t.mat")}});
  EXPECT_TRUE(has(e, "holds 2 variables (traj, gains)")) << e.what();
  EXPECT_TRUE(has(e, "say which with 'variable'")) << e.what();
}

TEST_F(MatRefusal, NoVariables) {
  write_mat(dir_ / "t.mat", MAT_FT_MAT5, {});
  const Error e = refusal({{"file", file("t.mat")}});
  EXPECT_TRUE(has(e, "holds no variables")) << e.what();
}

TEST_F(MatRefusal, VariablesThatAreNotARealDoubleMatrixOrAStructureWithTime) {
  Eigen::MatrixXd m = samples();
  const std::vector<std::pair<matvar_t*, std::string>> cases = {
      {int32_var("v", 5, 3), "is a 5 x 3 int32 matrix, not a real double matrix [t, u]"},
      {complex_var("v", m), "is a complex 40 x 4 double matrix, not"},
      {char_var("v", "abc"), "is a 1 x 3 char array, not"},
      {cube_var("v"), "is a 2 x 2 x 3 double array, not"},
      {double_var("v", m.col(0)), "only a time column"},
      {double_var("v", Eigen::MatrixXd(0, 0)), "is empty"},
      {structure_with_time("v", m.col(0), m.rightCols(3), false), "time is empty (Simulink's structure without time)"},
      {structure_with_time("v", m.col(0).head(39), m.rightCols(3)), "signals.values has 40 rows but time has 39 samples"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string name = "case" + std::to_string(i) + ".mat";
    write_mat(dir_ / name, MAT_FT_MAT5, {cases[i].first});
    const Error e = refusal({{"file", file(name)}});
    EXPECT_TRUE(has(e, "variable 'v'")) << e.what();
    EXPECT_TRUE(has(e, cases[i].second)) << "expected '" << cases[i].second << "' in: " << e.what();
    EXPECT_EQ(e.where().file, file(name));
  }
}

TEST_F(MatRefusal, StructWithoutSignalsAndStructArray) {
  std::size_t one[2] = {1, 1}, two[2] = {1, 2};
  const char* f[] = {"time"};
  matvar_t* s = Mat_VarCreateStruct("s", 2, one, f, 1);
  Mat_VarSetStructFieldByName(s, "time", 0, double_var("time", samples().col(0)));
  matvar_t* arr = Mat_VarCreateStruct("arr", 2, two, f, 1);
  write_mat(dir_ / "s.mat", MAT_FT_MAT5, {s, arr});
  Error e = refusal({{"file", file("s.mat")}, {"variable", "s"}});
  EXPECT_TRUE(has(e, "variable 's' is a struct without the field signals (its fields: time)")) << e.what();
  e = refusal({{"file", file("s.mat")}, {"variable", "arr"}});
  EXPECT_TRUE(has(e, "variable 'arr' is a 1 x 2 struct array")) << e.what();
}

TEST_F(MatRefusal, TimeNotIncreasingNamesTheRow) {
  Eigen::MatrixXd m = samples();
  m(2, 0) = m(0, 0);
  write_mat(dir_ / "t.mat", MAT_FT_MAT5, {double_var("traj", m)});
  const Error e = refusal({{"file", file("t.mat")}});
  EXPECT_EQ(e.where().field, "variable 'traj', row 3") << e.what();
  EXPECT_TRUE(has(e, "does not come after the previous row's time")) << e.what();
  EXPECT_EQ(e.where().file, file("t.mat"));
}

TEST_F(MatRefusal, TwoRowsAtOneTimeAreAJumpAndAThirdIsRefused) {
  Eigen::MatrixXd jump(4, 2);
  jump << 0, 0, 1, 1, 1, 5, 2, 6;
  write_mat(dir_ / "jump.mat", MAT_FT_MAT5, {double_var("traj", jump)});
  BlockHarness h = from_workspace({{"file", file("jump.mat")}});
  EXPECT_EQ(at(h, 0.5)(0), 0.5);
  EXPECT_EQ(at(h, 1)(0), 5);
  EXPECT_EQ(at(h, 1.5)(0), 5.5);
  Eigen::MatrixXd three(4, 2);
  three << 0, 0, 1, 1, 1, 5, 1, 6;
  write_mat(dir_ / "three.mat", MAT_FT_MAT73, {double_var("traj", three)});
  const Error e = refusal({{"file", file("three.mat")}});
  EXPECT_EQ(e.where().field, "variable 'traj', row 4") << e.what();
  EXPECT_TRUE(has(e, "time (column 1) 1 is the third row at that time")) << e.what();
}

TEST_F(MatRefusal, NaNNamesTheRowAndTheColumn) {
  Eigen::MatrixXd m = samples();
  m(3, 2) = std::nan("");
  write_mat(dir_ / "t.mat", MAT_FT_MAT73, {double_var("traj", m)});
  Error e = refusal({{"file", file("t.mat")}});
  EXPECT_EQ(e.where().field, "variable 'traj', row 4") << e.what();
  EXPECT_TRUE(has(e, "column 3 (data column 2) is NaN")) << e.what();

  Eigen::MatrixXd values = m.rightCols(3);
  Eigen::MatrixXd time = samples().col(0);
  values(3, 1) = 1.0;
  time(5) = INFINITY;
  write_mat(dir_ / "s.mat", MAT_FT_MAT5, {structure_with_time("s", time, values)});
  e = refusal({{"file", file("s.mat")}});
  EXPECT_EQ(e.where().field, "variable 's', row 6") << e.what();
  EXPECT_TRUE(has(e, "time is inf, not a finite number")) << e.what();
  values(1, 2) = -INFINITY;
  write_mat(dir_ / "s2.mat", MAT_FT_MAT5, {structure_with_time("s", samples().col(0), values)});
  e = refusal({{"file", file("s2.mat")}});
  EXPECT_EQ(e.where().field, "variable 's', row 2") << e.what();
  EXPECT_TRUE(has(e, "signals.values column 3 is -inf")) << e.what();
}

TEST_F(MatRefusal, Columns) {
  write_mat(dir_ / "t.mat", MAT_FT_MAT5, {double_var("traj", samples())});
  Error e = refusal({{"file", file("t.mat")}, {"columns", {1, 4}}});
  EXPECT_TRUE(has(e, "4 is not a data column of variable 'traj': it has 3 (1..3)")) << e.what();
  EXPECT_EQ(e.where().parameter, "columns");
  e = refusal({{"file", file("t.mat")}, {"columns", {0}}});
  EXPECT_TRUE(has(e, "0 is not a data column")) << e.what();
  e = refusal({{"file", file("t.mat")}, {"columns", {"x"}}});
  EXPECT_TRUE(has(e, "a MAT-file's columns are chosen by number")) << e.what();
  e = refusal({{"file", file("t.mat")}, {"columns", {1.5}}});
  EXPECT_TRUE(has(e, "expected column names or 1-based column numbers, found 1.5")) << e.what();
  e = refusal({{"file", file("t.mat")}, {"columns", Json::array()}});
  EXPECT_TRUE(has(e, "is empty")) << e.what();
  std::ofstream(dir_ / "t.csv") << "t,x\n0,1\n";
  e = refusal({{"file", file("t.csv")}, {"columns", {1}}});
  EXPECT_TRUE(has(e, "chooses a CSV file's columns by number")) << e.what();
  EXPECT_TRUE(has(e, "its header is: t,x")) << e.what();
}

TEST_F(MatRefusal, VariableWithoutAMatFile) {
  std::ofstream(dir_ / "t.csv") << "t,x\n0,1\n";
  Error e = refusal({{"file", file("t.csv")}, {"variable", "x"}});
  EXPECT_TRUE(has(e, "only names a variable of a MAT-file")) << e.what();
  EXPECT_EQ(e.where().parameter, "variable");
  e = refusal({{"time", {0, 1}}, {"data", {1, 2}}, {"variable", "x"}});
  EXPECT_TRUE(has(e, "only names a variable of a MAT-file")) << e.what();
}

// ---- Writing: ToWorkspace's MAT log, read back with matio directly ----

namespace {

const char* kLogDiagram = R"({
  "blockrun": 1, "name": "matlog", "simulation": {"dt": 0.25, "t_final": 1},
  "blocks": [
    {"name": "clk", "type": "Clock"},
    {"name": "gain", "type": "Gain", "params": {"gain": [[2], [-3]], "multiplication": "matrix"}},
    {"name": "arm", "type": "Subsystem", "params": {"diagram": {
      "blocks": [{"name": "in", "type": "Inport"},
                 {"name": "log_q", "type": "ToWorkspace", "params": {"labels": ["qa", "qb"], "format": "mat"}}],
      "links": [{"from": "in", "to": "log_q"}]}}},
    {"name": "plain", "type": "ToWorkspace"}
  ],
  "links": [{"from": "clk", "to": "gain"}, {"from": "gain", "to": "arm"}, {"from": "clk", "to": "plain"}]
})";

std::string char_text(const matvar_t* v) {
  if (!v || v->class_type != MAT_C_CHAR || !v->data) return "<not char>";
  if (v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16) {
    std::string s;
    for (std::size_t i = 0; i < v->nbytes / 2; ++i) s += static_cast<char>(static_cast<const std::uint16_t*>(v->data)[i]);
    return s;
  }
  return std::string(static_cast<const char*>(v->data), v->nbytes);
}

Eigen::MatrixXd double_of(const matvar_t* v) {
  if (!v || v->class_type != MAT_C_DOUBLE || v->rank != 2) return Eigen::MatrixXd(0, 0);
  Eigen::MatrixXd m(static_cast<Eigen::Index>(v->dims[0]), static_cast<Eigen::Index>(v->dims[1]));
  if (m.size()) std::memcpy(m.data(), v->data, static_cast<std::size_t>(m.size()) * sizeof(double));
  return m;
}

}  // namespace

TEST(MatFileWrite, ToWorkspaceWritesSimulinksStructureWithTime) {
  TempDir dir;
  Registry registry = standard_registry();
  Simulator sim(compile(*load_diagram_text(kLogDiagram, "matlog.json", registry), registry));
  RunOptions options;
  options.out_dir = dir.path();
  const RunResult result = sim.run(options);
  ASSERT_TRUE(result.completed);
  // The sink inside the subsystem went to MAT, the other one stays CSV (its own format).
  EXPECT_TRUE(fs::exists(dir / "arm.log_q.mat"));
  EXPECT_FALSE(fs::exists(dir / "arm.log_q.csv"));
  EXPECT_TRUE(fs::exists(dir / "plain.csv"));
  EXPECT_NE(std::find(result.files.begin(), result.files.end(), dir / "arm.log_q.mat"), result.files.end());

  mat_t* mat = Mat_Open((dir / "arm.log_q.mat").c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(mat, nullptr);
  EXPECT_EQ(Mat_GetVersion(mat), MAT_FT_MAT5);
  std::size_t n = 0;
  char** names = Mat_GetDir(mat, &n);
  ASSERT_EQ(n, 1u);
  EXPECT_STREQ(names[0], "arm_log_q");
  matvar_t* s = Mat_VarRead(mat, "arm_log_q");
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->class_type, MAT_C_STRUCT);
  // t = 0, 0.25, .., 1; values (2t, -3t).
  Eigen::MatrixXd time(5, 1), values(5, 2);
  for (int k = 0; k < 5; ++k) {
    time(k) = 0.25 * k;
    values(k, 0) = 2 * 0.25 * k;
    values(k, 1) = -3 * 0.25 * k;
  }
  EXPECT_EQ(double_of(Mat_VarGetStructFieldByName(s, "time", 0)), time);
  matvar_t* signals = Mat_VarGetStructFieldByName(s, "signals", 0);
  ASSERT_NE(signals, nullptr);
  EXPECT_EQ(double_of(Mat_VarGetStructFieldByName(signals, "values", 0)), values);
  EXPECT_EQ(double_of(Mat_VarGetStructFieldByName(signals, "dimensions", 0)), Eigen::MatrixXd::Constant(1, 1, 2.0));
  matvar_t* labels = Mat_VarGetStructFieldByName(signals, "labels", 0);
  ASSERT_NE(labels, nullptr);
  ASSERT_EQ(labels->class_type, MAT_C_CELL);
  ASSERT_EQ(labels->dims[0] * labels->dims[1], 2u);
  EXPECT_EQ(char_text(Mat_VarGetCell(labels, 0)), "qa");
  EXPECT_EQ(char_text(Mat_VarGetCell(labels, 1)), "qb");
  EXPECT_EQ(char_text(Mat_VarGetStructFieldByName(s, "blockName", 0)), "arm/log_q");
  Mat_VarFree(s);
  Mat_Close(mat);

  // The library API still hands the log over as a matrix.
  const Eigen::MatrixXd log = sim.log("arm.log_q");
  EXPECT_EQ(log.col(0), time);
  EXPECT_EQ(log.rightCols(2), values);
}

TEST(MatFileWrite, RunOptionsFormatOverridesEverySink) {
  TempDir dir;
  Registry registry = standard_registry();
  Simulator sim(compile(*load_diagram_text(kLogDiagram, "matlog.json", registry), registry));
  RunOptions options;
  options.out_dir = dir.path();
  options.log_format = LogFormat::Mat;
  ASSERT_TRUE(sim.run(options).completed);
  EXPECT_TRUE(fs::exists(dir / "plain.mat"));
  EXPECT_FALSE(fs::exists(dir / "plain.csv"));
  // Read back through FromWorkspace: a blockrun MAT log is a structure with time it plays back.
  BlockHarness h = from_workspace({{"file", (dir / "plain.mat").string()}});
  EXPECT_EQ(at(h, 0.5)(0), 0.5);
  EXPECT_EQ(at(h, 0.6)(0), 0.6);

  options.log_format = LogFormat::Csv;
  TempDir dir2;
  options.out_dir = dir2.path();
  ASSERT_TRUE(sim.run(options).completed);
  EXPECT_TRUE(fs::exists(dir2 / "arm.log_q.csv"));
  EXPECT_FALSE(fs::exists(dir2 / "arm.log_q.mat"));
}

TEST(MatFileWrite, VariableNames) {
  EXPECT_EQ(matfile::variable_name("log_q"), "log_q");
  EXPECT_EQ(matfile::variable_name("arm.inner.log_q"), "arm_inner_log_q");
  EXPECT_EQ(matfile::variable_name("2nd"), "x2nd");
  EXPECT_EQ(matfile::variable_name("_e"), "x_e");
  EXPECT_EQ(matfile::variable_name("a-b c"), "a_b_c");
  EXPECT_EQ(matfile::variable_name(std::string(70, 'q')), std::string(63, 'q'));
}

#include "engine/io/matfile.hpp"

#include <matio.h>


#include <cerrno>
#include <cstring>
#include <memory>
#include <mutex>

#include "engine/error.hpp"
#include "engine/io/shared_library.hpp"

namespace blockrun::matfile {

namespace {

// matio is opened when a MAT-file is first read or written, not linked: through HDF5 it brings
// some forty libraries (curl, TLS, Kerberos...), whose loading and relocation took 12 ms of every
// run, a tenth of loading and compiling a diagram of 10,000 blocks that writes no MAT-file.
// The functions used, named once for the table's members and for binding them.
#define BLOCKRUN_MATIO_FUNCTIONS(X)                                                                  \
  X(Close) X(CreateVer) X(GetDir) X(GetVersion) X(LogInitFunc) X(Open) X(VarCreate) X(VarCreateStruct) \
  X(VarFree) X(VarGetNumberOfFields) X(VarGetStructFieldByIndex) X(VarGetStructFieldnames) X(VarRead)   \
  X(VarSetStructFieldByName) X(VarWrite)

struct Matio {
#define BLOCKRUN_MATIO_MEMBER(name) decltype(&Mat_##name) name;
  BLOCKRUN_MATIO_FUNCTIONS(BLOCKRUN_MATIO_MEMBER)
#undef BLOCKRUN_MATIO_MEMBER
};

const Matio& matio() {
  static const Matio m = [] {
    const SharedLibrary library(BLOCKRUN_MATIO_LIBRARY, "matio, the MAT-file library",
                                "install it (tools/install-deps.sh: libmatio-dev)");
    Matio m{};
#define BLOCKRUN_MATIO_BIND(name) library.bind(m.name, "Mat_" #name);
    BLOCKRUN_MATIO_FUNCTIONS(BLOCKRUN_MATIO_BIND)
#undef BLOCKRUN_MATIO_BIND
    return m;
  }();
  return m;
}
#undef BLOCKRUN_MATIO_FUNCTIONS

// matio reports through a log function (by default printed on stderr): caught here, the last
// message of this thread goes into the Error.
thread_local std::string last_message;

void capture(int level, char* message) {
  (void)level;
  last_message = message ? message : "";
}

void quiet_matio() {
  static std::once_flag once;
  std::call_once(once, [] { matio().LogInitFunc("blockrun", capture); });
  last_message.clear();
}

std::string matio_says() { return last_message.empty() ? std::string() : " (matio: " + last_message + ")"; }

std::string dims_text(const matvar_t* v) {
  std::string s;
  for (int i = 0; i < v->rank; ++i) s += (i ? " x " : "") + std::to_string(v->dims[i]);
  return s;
}

std::string class_name(const matvar_t* v) {
  if (v->isLogical) return "logical";
  switch (v->class_type) {
    case MAT_C_CELL: return "cell";
    case MAT_C_STRUCT: return "struct";
    case MAT_C_OBJECT: return "object";
    case MAT_C_CHAR: return "char";
    case MAT_C_SPARSE: return "sparse";
    case MAT_C_DOUBLE: return "double";
    case MAT_C_SINGLE: return "single";
    case MAT_C_INT8: return "int8";
    case MAT_C_UINT8: return "uint8";
    case MAT_C_INT16: return "int16";
    case MAT_C_UINT16: return "uint16";
    case MAT_C_INT32: return "int32";
    case MAT_C_UINT32: return "uint32";
    case MAT_C_INT64: return "int64";
    case MAT_C_UINT64: return "uint64";
    case MAT_C_FUNCTION: return "function handle";
    case MAT_C_OPAQUE: return "opaque object";
    default: return "unknown";
  }
}

Value convert(matvar_t* v) {
  Value out;
  if (!v) {
    out.what = "unreadable";
    return out;
  }
  const std::string dims = dims_text(v);
  const std::string cls = class_name(v);
  if (v->class_type == MAT_C_STRUCT) {
    std::size_t count = 1;
    for (int i = 0; i < v->rank; ++i) count *= v->dims[i];
    out.what = "a " + dims + " struct" + (count == 1 ? "" : " array");
    if (count != 1) return out;
    out.kind = Value::Kind::Struct;
    const unsigned n = matio().VarGetNumberOfFields(v);
    char* const* names = matio().VarGetStructFieldnames(v);
    for (unsigned i = 0; i < n; ++i) {
      out.field_names.push_back(names && names[i] ? names[i] : "");
      out.fields.push_back(convert(matio().VarGetStructFieldByIndex(v, i, 0)));
    }
    return out;
  }
  if (v->class_type == MAT_C_DOUBLE && !v->isComplex && !v->isLogical && v->rank == 2 &&
      (v->data_type == MAT_T_DOUBLE || v->dims[0] * v->dims[1] == 0)) {
    out.kind = Value::Kind::Matrix;
    out.what = "a " + dims + " double matrix";
    const auto rows = static_cast<Eigen::Index>(v->dims[0]), cols = static_cast<Eigen::Index>(v->dims[1]);
    out.matrix.resize(rows, cols);
    if (rows * cols > 0) {
      if (!v->data) {
        out.kind = Value::Kind::Other;
        out.what += " without data";
        return out;
      }
      std::memcpy(out.matrix.data(), v->data, static_cast<std::size_t>(rows * cols) * sizeof(double));
    }
    return out;
  }
  out.what = std::string("a ") + (v->isComplex ? "complex " : "") + dims + " " + cls +
             (v->class_type == MAT_C_CELL || v->class_type == MAT_C_CHAR || v->rank != 2 ? " array" : " matrix");
  return out;
}

}  // namespace

const Value* Value::field(const std::string& name) const {
  for (std::size_t i = 0; i < field_names.size(); ++i)
    if (field_names[i] == name) return &fields[i];
  return nullptr;
}

Reader::Reader(const std::filesystem::path& path) : path_(path) {
  quiet_matio();
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw Error("cannot open the MAT-file", Where::in_file(path.string()), "the path is relative to the diagram's folder");
  if (size == 0) throw Error("is empty, not a MAT-file", Where::in_file(path.string()), "save the data from MATLAB or Octave with save('file.mat', 'name')");
  mat_t* mat = matio().Open(path.c_str(), MAT_ACC_RDONLY);
  if (!mat)
    throw Error("is not a MAT-file" + matio_says(), Where::in_file(path.string()),
                "a file ending in .mat is read as a MATLAB MAT-file (levels 5, 7, 7.3); a CSV file should end in .csv");
  mat_ = mat;
  std::size_t n = 0;
  char** dir = matio().GetDir(mat, &n);
  if (!dir && n != 0) {
    matio().Close(mat);
    mat_ = nullptr;
    throw Error("cannot list the variables of the MAT-file" + matio_says(), Where::in_file(path.string()));
  }
  for (std::size_t i = 0; i < n; ++i) names_.push_back(dir[i] ? dir[i] : "");
}

Reader::~Reader() {
  if (mat_) matio().Close(static_cast<mat_t*>(mat_));
}

std::string Reader::level() const {
  switch (matio().GetVersion(static_cast<mat_t*>(mat_))) {
    case MAT_FT_MAT73: return "7.3";
    case MAT_FT_MAT5: return "5";
    case MAT_FT_MAT4: return "4";
    default: return "unknown";
  }
}

Value Reader::read(const std::string& name) const {
  quiet_matio();
  matvar_t* v = matio().VarRead(static_cast<mat_t*>(mat_), name.c_str());
  if (!v)
    throw Error("cannot read the variable '" + name + "'" + matio_says(), Where::in_file(path_.string()));
  Value out = convert(v);
  matio().VarFree(v);
  return out;
}

std::string variable_name(const std::string& log_name) {
  std::string s;
  for (char c : log_name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    s += ok ? c : '_';
  }
  if (s.empty() || !((s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z'))) s = "x" + s;
  if (s.size() > 63) s.resize(63);
  return s;
}

namespace {

// Owns a matvar_t until it is handed to a parent (release) or freed.
struct Var {
  matvar_t* v;
  explicit Var(matvar_t* p) : v(p) {
    if (!v) throw Error("matio could not create a variable" + matio_says());
  }
  ~Var() {
    if (v) matio().VarFree(v);
  }
  Var(const Var&) = delete;
  Var& operator=(const Var&) = delete;
  matvar_t* release() {
    matvar_t* p = v;
    v = nullptr;
    return p;
  }
};

matvar_t* char_var(const char* name, const std::string& text) {
  std::size_t dims[2] = {1, text.size()};
  return matio().VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(text.data()), 0);
}

// A double matrix over `data` (column-major, rows x cols), not copied: `data` outlives the write.
matvar_t* double_var(const char* name, const double* data, std::size_t rows, std::size_t cols) {
  std::size_t dims[2] = {rows, cols};
  return matio().VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(data), MAT_F_DONT_COPY_DATA);
}

void set_field(matvar_t* s, const char* name, Var& field) {
  matio().VarSetStructFieldByName(s, name, 0, field.release());
}

}  // namespace

void write_structure_with_time(const std::filesystem::path& path, const std::string& variable,
                               const Eigen::Ref<const Eigen::MatrixXd>& log, const std::vector<std::string>& labels,
                               const std::string& block_name) {
  if (log.rows() > 0 && log.outerStride() != log.rows())  // time and values are read as one block
    return write_structure_with_time(path, variable, Eigen::MatrixXd(log), labels, block_name);
  quiet_matio();
  const auto rows = static_cast<std::size_t>(log.rows());
  const std::size_t n = labels.size();
  if (log.rows() > 0 && static_cast<std::size_t>(log.cols()) != n + 1)
    throw Error("a log of " + std::to_string(log.cols()) + " columns has " + std::to_string(n) + " labels",
                Where::in_file(path.string()));

  std::size_t one[2] = {1, 1};
  const char* signal_fields[] = {"values", "dimensions", "labels"};
  Var signals(matio().VarCreateStruct("signals", 2, one, signal_fields, 3));
  Var values(double_var("values", rows ? log.data() + rows : nullptr, rows, n));
  set_field(signals.v, "values", values);
  const double width = static_cast<double>(n);
  std::size_t scalar[2] = {1, 1};
  Var dimensions(matio().VarCreate("dimensions", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, scalar, const_cast<double*>(&width), 0));
  set_field(signals.v, "dimensions", dimensions);
  std::vector<matvar_t*> cells;
  for (const auto& label : labels) cells.push_back(char_var(nullptr, label));
  std::size_t cell_dims[2] = {1, n};
  Var cell(matio().VarCreate("labels", MAT_C_CELL, MAT_T_CELL, 2, cell_dims, cells.data(), 0));
  set_field(signals.v, "labels", cell);

  const char* top_fields[] = {"time", "signals", "blockName"};
  Var top(matio().VarCreateStruct(variable.c_str(), 2, one, top_fields, 3));
  Var time(double_var("time", rows ? log.data() : nullptr, rows, 1));
  set_field(top.v, "time", time);
  set_field(top.v, "signals", signals);
  Var name(char_var("blockName", block_name));
  set_field(top.v, "blockName", name);

  errno = 0;
  mat_t* mat = matio().CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  if (!mat) throw write_failure(path.string(), "the MAT-file" + matio_says(), errno);
  const int status = matio().VarWrite(mat, top.v, MAT_COMPRESSION_NONE);
  const int write_errno = errno;
  const int closed = matio().Close(mat);
  const int error_number = write_errno != 0 ? write_errno : errno;
  // matio does not always look at what fwrite and fclose return: a full disk or a file-size limit
  // is also told by the errno they leave and by a file shorter than its numbers.
  const bool write_error = error_number == ENOSPC || error_number == EFBIG || error_number == EDQUOT || error_number == EIO;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  const std::uintmax_t numbers = 128 + rows * (n + 1) * sizeof(double);  // the header, time and values
  if (status != 0 || closed != 0 || write_error || ec || size < numbers)
    throw write_failure(path.string(), "the MAT-file" + matio_says(), error_number);
}

void write_variables(const std::filesystem::path& path, const std::vector<std::pair<std::string, Eigen::MatrixXd>>& matrices,
                     const std::vector<std::pair<std::string, std::vector<std::string>>>& names) {
  quiet_matio();
  std::vector<std::unique_ptr<Var>> vars;
  for (const auto& [name, m] : matrices)
    vars.push_back(std::make_unique<Var>(double_var(name.c_str(), m.size() ? m.data() : nullptr,
                                                    static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols()))));
  for (const auto& [name, list] : names) {
    std::vector<matvar_t*> cells;
    for (const auto& text : list) cells.push_back(char_var(nullptr, text));
    std::size_t dims[2] = {list.size(), 1};
    vars.push_back(std::make_unique<Var>(matio().VarCreate(name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims, cells.data(), 0)));
  }
  errno = 0;
  mat_t* mat = matio().CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  if (!mat) throw write_failure(path.string(), "the MAT-file" + matio_says(), errno);
  int status = 0;
  for (const auto& v : vars) status = matio().VarWrite(mat, v->v, MAT_COMPRESSION_NONE) != 0 ? 1 : status;
  const int write_errno = errno;
  const int closed = matio().Close(mat);
  if (status != 0 || closed != 0) throw write_failure(path.string(), "the MAT-file" + matio_says(), write_errno ? write_errno : errno);
}

}  // namespace blockrun::matfile

#include "engine/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace blockrun {

std::string to_string(ParamKind kind) {
  switch (kind) {
    case ParamKind::Number: return "number";
    case ParamKind::Vector: return "vector";
    case ParamKind::Matrix: return "matrix";
    case ParamKind::Integer: return "integer";
    case ParamKind::Bool: return "bool";
    case ParamKind::String: return "string";
    case ParamKind::Choice: return "choice";
    case ParamKind::StringList: return "list of strings";
    case ParamKind::Definition: return "definition";
    case ParamKind::Json: return "json";
  }
  return "?";
}

namespace {
ParamSpec make_spec(std::string name, ParamKind kind, std::optional<Json> default_value, std::string doc) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.kind = kind;
  spec.default_value = std::move(default_value);
  spec.doc = std::move(doc);
  return spec;
}
std::optional<Json> or_required(Json value) {
  if (value.is_null()) return std::nullopt;
  return value;
}
}  // namespace

ParamSpec ParamSpec::number(std::string name, Json d, std::string doc) { return make_spec(std::move(name), ParamKind::Number, or_required(std::move(d)), std::move(doc)); }
ParamSpec ParamSpec::vector(std::string name, Json d, std::string doc) { return make_spec(std::move(name), ParamKind::Vector, or_required(std::move(d)), std::move(doc)); }
ParamSpec ParamSpec::matrix(std::string name, Json d, std::string doc) { return make_spec(std::move(name), ParamKind::Matrix, or_required(std::move(d)), std::move(doc)); }
ParamSpec ParamSpec::integer(std::string name, Json d, std::string doc) { return make_spec(std::move(name), ParamKind::Integer, or_required(std::move(d)), std::move(doc)); }
ParamSpec ParamSpec::boolean(std::string name, bool d, std::string doc) { return make_spec(std::move(name), ParamKind::Bool, Json(d), std::move(doc)); }
ParamSpec ParamSpec::string(std::string name, Json d, std::string doc) { return make_spec(std::move(name), ParamKind::String, or_required(std::move(d)), std::move(doc)); }
ParamSpec ParamSpec::strings(std::string name, Json d, std::string doc) { return make_spec(std::move(name), ParamKind::StringList, or_required(std::move(d)), std::move(doc)); }
ParamSpec ParamSpec::definition(std::string name, std::string section, std::string entry, std::string doc) {
  ParamSpec spec = make_spec(std::move(name), ParamKind::Definition, std::nullopt, std::move(doc));
  spec.section = std::move(section);
  spec.entry = std::move(entry);
  return spec;
}
ParamSpec ParamSpec::json(std::string name, Json d, std::string doc) { return make_spec(std::move(name), ParamKind::Json, or_required(std::move(d)), std::move(doc)); }
ParamSpec ParamSpec::choice(std::string name, std::vector<std::string> choices, std::string d, std::string doc) {
  ParamSpec spec = make_spec(std::move(name), ParamKind::Choice, Json(std::move(d)), std::move(doc));
  spec.choices = std::move(choices);
  return spec;
}

Params::Params(Where&& where) : data_(std::make_shared<Data>(std::move(where))) {}

Params::Params(Where&& place, std::string_view block, std::string_view type)
    : data_(std::make_shared<Data>(std::move(place), block, type)) {}

Params::Params(std::string block, std::string type, Where where) : Params(std::move(where)) {
  data_->where.block = std::move(block);
  data_->where.type = std::move(type);
}

Params::Data& Params::mutable_data() {
  if (data_.use_count() > 1) data_ = std::make_shared<Data>(*data_);
  return *data_;
}

namespace {
template <class Entries>
auto entry_at(Entries& entries, std::string_view name) {
  return std::lower_bound(entries.begin(), entries.end(), name,
                          [](const auto& entry, std::string_view n) { return entry.first < n; });
}
}  // namespace

// Read one by one, the length before the characters: a block has a handful, and a binary search
// compared whole names (a call to memcmp each) to find one.
const Params::Entry* Params::Data::find(std::string_view name) const {
  for (const auto& [entry_name, entry] : entries)
    if (std::string_view(entry_name) == name) return &entry;  // (the lengths first)
  return nullptr;
}

bool Params::has(std::string_view name) const { return data_->find(name) != nullptr; }
bool Params::given(std::string_view name) const {
  const Entry* e = data_->find(name);
  return e && e->given;
}

const Params::Entry& Params::entry(std::string_view name) const {
  const Entry* e = data_->find(name);
  if (!e) throw error(name, "has no value and no default");
  return *e;
}

template <class T>
const T& Params::get(std::string_view name, const char* what) const {
  const Entry& e = entry(name);
  if (const T* value = std::get_if<T>(&e.value)) return *value;
  throw error(name, std::string("is not ") + what + " (the block read it as one; a bug in the block's declaration)");
}

const Eigen::MatrixXd& Params::matrix(std::string_view name) const { return get<Eigen::MatrixXd>(name, "a number"); }

double Params::number(std::string_view name) const {
  const Eigen::MatrixXd& m = matrix(name);
  if (m.size() != 1) throw error(name, "must be a scalar, not " + std::to_string(m.rows()) + "x" + std::to_string(m.cols()));
  return m(0, 0);
}

Eigen::VectorXd Params::vector(std::string_view name) const {
  const Eigen::MatrixXd& m = matrix(name);
  if (m.cols() != 1) throw error(name, "must be a vector (a JSON array of numbers), not a matrix");
  return m.col(0);
}

long Params::integer(std::string_view name) const { return get<long>(name, "an integer"); }
bool Params::boolean(std::string_view name) const { return get<bool>(name, "a bool"); }
const std::string& Params::string(std::string_view name) const { return get<std::string>(name, "a string"); }
const std::vector<std::string>& Params::strings(std::string_view name) const { return get<std::vector<std::string>>(name, "a list of strings"); }
const Definition& Params::definition(std::string_view name) const {
  return *get<std::shared_ptr<const Definition>>(name, "a definition's name");
}
const Json& Params::json(std::string_view name) const { return get<Json>(name, "JSON"); }

Error Params::error(std::string_view name, std::string message, std::string hint) const {
  Where w = data_->where;
  if (const Entry* e = data_->find(name); e && e->line > 0) {
    w.line = e->line;
    w.column = e->column;
  }
  w.parameter = name;
  return Error(std::move(message), w, std::move(hint));
}

Error Params::block_error(std::string message, std::string hint) const {
  return Error(std::move(message), data_->where, std::move(hint));
}

std::string Params::resolve_path(const std::string& path) const {
  std::filesystem::path p(path);
  if (p.is_absolute() || data_->base_dir.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(data_->base_dir) / p).lexically_normal().string();
}

bool Params::same_values(const Params& other) const {
  if (data_ == other.data_) return true;
  const auto& a = data_->entries;
  const auto& b = other.data_->entries;
  if (a.size() != b.size() || data_->base_dir != other.data_->base_dir) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].first != b[i].first || a[i].second.given != b[i].second.given) return false;
    const Value& x = a[i].second.value;
    const Value& y = b[i].second.value;
    if (x.index() != y.index()) return false;
    if (const auto* m = std::get_if<Eigen::MatrixXd>(&x)) {
      const Eigen::MatrixXd& n = std::get<Eigen::MatrixXd>(y);
      // Bit for bit: -0 and 0 differ (1/x does), and NaN is the NaN it was.
      if (m->rows() != n.rows() || m->cols() != n.cols() ||
          std::memcmp(m->data(), n.data(), sizeof(double) * static_cast<std::size_t>(m->size())) != 0)
        return false;
    } else if (!(x == y)) {
      return false;
    }
  }
  return true;
}

void Params::set(const std::string& name, Value value, bool given, const Where& where) {
  set(name, std::move(value), given, where.line, where.column);
}

void Params::set(const std::string& name, Value value, bool given, int line, int column) {
  auto& entries = mutable_data().entries;
  Entry entry{std::move(value), given, line, column};
  const auto it = entry_at(entries, name);
  if (it != entries.end() && it->first == name) {
    it->second = std::move(entry);
    return;
  }
  const std::size_t at = static_cast<std::size_t>(it - entries.begin());  // (emplace_back may move them)
  entries.emplace_back(name, std::move(entry));
  std::rotate(entries.begin() + at, entries.end() - 1, entries.end());
}

}  // namespace blockrun

namespace blockrun {

namespace {
Json number_json(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");  // JSON has no infinities
}
}  // namespace

Json Params::to_json() const {
  Json out = Json::object();
  for (const auto& [name, e] : data_->entries) {
    Json value;
    if (const auto* m = std::get_if<Eigen::MatrixXd>(&e.value)) {
      if (m->size() == 1) {
        value = number_json((*m)(0, 0));
      } else {
        value = Json::array();
        for (Eigen::Index r = 0; r < m->rows(); ++r) {
          Json row = Json::array();
          for (Eigen::Index c = 0; c < m->cols(); ++c) row.push_back(number_json((*m)(r, c)));
          value.push_back(m->cols() == 1 ? row[0] : row);
        }
      }
    } else if (const auto* l = std::get_if<long>(&e.value)) {
      value = *l;
    } else if (const auto* b = std::get_if<bool>(&e.value)) {
      value = *b;
    } else if (const auto* s = std::get_if<std::string>(&e.value)) {
      value = *s;
    } else if (const auto* v = std::get_if<std::vector<std::string>>(&e.value)) {
      value = *v;
    } else if (const auto* d = std::get_if<std::shared_ptr<const Definition>>(&e.value)) {
      value = Json{{(*d)->entry, (*d)->name}, {"source", (*d)->source}};
    } else if (const auto* j = std::get_if<Json>(&e.value)) {
      value = *j;
    }
    out[name] = Json{{"value", value}, {"given", e.given}};
  }
  return out;
}

}  // namespace blockrun

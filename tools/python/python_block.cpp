#include "tools/python/python_block.hpp"

#include <pybind11/numpy.h>

#include <cstring>
#include <memory>

#include "engine/block.hpp"

namespace py = pybind11;

namespace blockrun::python {
namespace {

// A signal as the class's methods see it (docs/python.md#blocks-written-in-python): a 1x1 as a
// float, an n x 1 as a 1-D array, a matrix as a 2-D array (copies: the method may keep them).
py::object to_python(const double* data, int rows, int cols) {
  if (rows == 1 && cols == 1) return py::float_(data[0]);
  if (cols == 1) return py::array_t<double>(rows, data);
  py::array_t<double, py::array::f_style> a({rows, cols});
  std::memcpy(a.mutable_data(), data, sizeof(double) * static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  return a;
}

py::object vector_to_python(const double* data, int n) { return py::array_t<double>(n, data); }

// Reads `value` (a number, a sequence, an array) into rows x cols doubles, column by column;
// returns what is wrong with it, or "".
std::string from_python(const py::handle& value, double* out, int rows, int cols) {
  const int count = rows * cols;
  if (count == 1 && (PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr()))) {
    out[0] = PyFloat_AsDouble(value.ptr());
    return {};
  }
  py::array_t<double, py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a) {
    PyErr_Clear();
    return "returned " + std::string(py::str(py::type::handle_of(value).attr("__name__"))) + ", not a number or an array";
  }
  const auto shape = [&] {
    std::string s = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
    return s + (a.ndim() == 1 ? ",)" : ")");
  };
  const std::string expected = std::to_string(rows) + "x" + std::to_string(cols);
  if (a.ndim() == 2) {
    if (a.shape(0) != rows || a.shape(1) != cols) return "returned an array of shape " + shape() + ", expected " + expected;
    auto v = a.unchecked<2>();
    for (int c = 0; c < cols; ++c)
      for (int r = 0; r < rows; ++r) out[c * rows + r] = v(r, c);
    return {};
  }
  if (a.ndim() > 2 || a.size() != count || (a.ndim() == 1 && rows != 1 && cols != 1))
    return "returned " + (a.ndim() == 0 ? std::string("a number") : "an array of shape " + shape()) + ", expected " + expected;
  std::memcpy(out, a.data(), sizeof(double) * static_cast<std::size_t>(count));
  return {};
}

// "ZeroDivisionError: division by zero", for a run failure's message.
std::string python_failure(const py::error_already_set& e, const char* method) {
  std::string type = "an exception";
  std::string text;
  try {
    type = py::str(e.type().attr("__name__"));
    text = py::str(e.value());
  } catch (...) {
  }
  return std::string(method) + "() raised " + type + (text.empty() ? "" : ": " + text);
}

class PythonBlock final : public Block {
 public:
  PythonBlock(const Params& params, std::shared_ptr<const PythonBlockType> type) : Block(params), type_(std::move(type)) {
    const PythonBlockType& t = *type_;
    for (const auto& [name, size] : t.inputs) {
      bool through = false;
      for (const auto& f : t.feedthrough) through = through || f == name;
      add_input(name, through);
    }
    for (const auto& [name, size] : t.outputs) add_output(name);
    if (!t.states.empty()) declare_continuous_state();
    if (!t.discrete_states.empty()) declare_state();
    discrete_ = t.discrete_states;
    std::string failure;
    {
      py::gil_scoped_acquire gil;
      try {
        // The parameters are attributes of the instance, set before its __init__ runs.
        py::object cls = t.cls;
        instance_ = cls.attr("__new__")(cls);
        for (const auto& [name, fallback] : t.parameters) instance_.attr(name.c_str()) = parameter_value(params, name, fallback);
        if (!cls.attr("__init__").is(py::module_::import("builtins").attr("object").attr("__init__"))) instance_.attr("__init__")();
        if (!t.outputs.empty()) output_ = instance_.attr("output");
        if (!t.states.empty()) derivatives_ = instance_.attr("derivatives");
        if (!t.discrete_states.empty()) update_ = instance_.attr("update");
      } catch (const py::error_already_set& e) {
        failure = python_failure(e, "__init__");
      }
    }
    if (!failure.empty()) throw params.block_error(failure, "the Python class " + t.name + " could not be made");
  }

  ~PythonBlock() override {
    if (!Py_IsInitialized()) {  // the interpreter is gone: nothing to give back
      instance_.release(), output_.release(), derivatives_.release(), update_.release();
      return;
    }
    py::gil_scoped_acquire gil;
    instance_ = py::object(), output_ = py::object(), derivatives_ = py::object(), update_ = py::object();
  }

  // A declared size is checked; an undeclared output has the size of the state (continuous or
  // discrete, as a column), else of the first input, else 1x1.
  void infer_sizes(SizeContext& sizes) override {
    const PythonBlockType& t = *type_;
    for (int i = 0; i < input_count(); ++i)
      if (const auto& size = t.inputs[i].second; size && sizes.input_known(i))
        sizes.expect_input(i, {size->first, size->second}, "the size the Python class " + t.name + " declares");
    const int states = static_cast<int>(t.states.size() + t.discrete_states.size());
    for (int o = 0; o < output_count(); ++o) {
      if (const auto& size = t.outputs[o].second) sizes.set_output(o, {size->first, size->second});
      else if (states > 0) sizes.set_output(o, {states, 1});
    }
    for (int o = 0; o < output_count(); ++o)
      if (!t.outputs[o].second && states == 0) sizes.set_output(o, input_count() > 0 ? sizes.input(0) : Size{1, 1});
  }

  int continuous_state_size() const override { return static_cast<int>(type_->states.size()); }

  void initialize() override {
    if (!type_->states.empty()) std::memcpy(continuous_state().data(), type_->states.data(), sizeof(double) * type_->states.size());
    discrete_ = type_->discrete_states;
  }

  void output(const Step& step) override {
    std::string failure;
    {
      py::gil_scoped_acquire gil;
      try {
        py::object result = call(output_, step.t);
        failure = write_outputs(result);
      } catch (const py::error_already_set& e) {
        failure = python_failure(e, "output");
      }
    }
    if (!failure.empty()) throw run_failure(step, failure);
  }

  void derivatives(const Step& step) override {
    std::string failure;
    {
      py::gil_scoped_acquire gil;
      try {
        py::object result = call(derivatives_, step.t);
        failure = from_python(result, state_derivative().data(), continuous_state_size(), 1);
        if (!failure.empty()) failure = "derivatives() " + failure;
      } catch (const py::error_already_set& e) {
        failure = python_failure(e, "derivatives");
      }
    }
    if (!failure.empty()) throw run_failure(step, failure);
  }

  void update(const Step& step) override {
    if (discrete_.empty()) return;
    std::string failure;
    {
      py::gil_scoped_acquire gil;
      try {
        py::object result = call(update_, step.t);
        failure = from_python(result, discrete_.data(), static_cast<int>(discrete_.size()), 1);
        if (!failure.empty()) failure = "update() " + failure;
      } catch (const py::error_already_set& e) {
        failure = python_failure(e, "update");
      }
    }
    if (!failure.empty()) throw run_failure(step, failure);
  }

 private:
  // A parameter's value as the instance's attribute: a bool, a string, or a number as a float
  // (an array when the default is one: a vector 1-D, a matrix 2-D).
  static py::object parameter_value(const Params& params, const std::string& name, const py::object& fallback) {
    if (py::isinstance<py::bool_>(fallback)) return py::bool_(params.boolean(name));
    if (py::isinstance<py::str>(fallback)) return py::str(params.string(name));
    const Eigen::MatrixXd& m = params.matrix(name);
    const bool array = !(py::isinstance<py::float_>(fallback) || py::isinstance<py::int_>(fallback));
    if (m.size() == 1 && !array) return py::float_(m(0, 0));
    if (m.cols() == 1) return vector_to_python(m.data(), static_cast<int>(m.rows()));
    return to_python(m.data(), static_cast<int>(m.rows()), static_cast<int>(m.cols()));
  }

  // method(t, [x,] u1, u2, ...), x the continuous or the discrete state.
  py::object call(const py::object& method, double t) {
    const bool has_state = !type_->states.empty() || !discrete_.empty();
    const int n = 1 + (has_state ? 1 : 0) + input_count();
    py::tuple args(n);
    int a = 0;
    args[a++] = py::float_(t);
    if (!type_->states.empty()) args[a++] = vector_to_python(continuous_state().data(), continuous_state_size());
    else if (!discrete_.empty()) args[a++] = vector_to_python(discrete_.data(), static_cast<int>(discrete_.size()));
    for (int i = 0; i < input_count(); ++i) {
      const ConstSignal u = in(i);
      args[a++] = to_python(u.data(), static_cast<int>(u.rows()), static_cast<int>(u.cols()));
    }
    PyObject* result = PyObject_Call(method.ptr(), args.ptr(), nullptr);
    if (!result) throw py::error_already_set();
    return py::reinterpret_steal<py::object>(result);
  }

  // One output: the value; several: a tuple (or list) of them, in order.
  std::string write_outputs(const py::object& result) {
    const int n = output_count();
    if (n == 1) return write_output(0, result);
    if (!py::isinstance<py::tuple>(result) && !py::isinstance<py::list>(result))
      return "output() returned one value, expected a tuple of " + std::to_string(n) + " (one per output)";
    const py::sequence values = result;
    if (static_cast<int>(values.size()) != n)
      return "output() returned " + std::to_string(values.size()) + " values, expected " + std::to_string(n) + " (one per output)";
    for (int o = 0; o < n; ++o)
      if (std::string failure = write_output(o, values[o]); !failure.empty()) return failure;
    return {};
  }
  std::string write_output(int o, const py::handle& value) {
    Signal y = out(o);
    std::string failure = from_python(value, y.data(), static_cast<int>(y.rows()), static_cast<int>(y.cols()));
    return failure.empty() ? failure : "output() for '" + output_port(o).name + "' " + failure;
  }

  std::shared_ptr<const PythonBlockType> type_;
  py::object instance_, output_, derivatives_, update_;
  std::vector<double> discrete_;
};

Json json_of(const py::object& value) {
  py::object text = py::module_::import("json").attr("dumps")(value.attr("tolist")());
  return Json::parse(std::string(py::str(text)));
}

std::string port_doc(const PortSpec& port) {
  if (!port.second) return "any size";
  return std::to_string(port.second->first) + "x" + std::to_string(port.second->second);
}

}  // namespace

BlockInfo python_block_info(PythonBlockType spec) {
  // Made and dropped with the GIL held: the type holds the Python class.
  std::shared_ptr<const PythonBlockType> type(new PythonBlockType(std::move(spec)), [](const PythonBlockType* t) {
    if (!Py_IsInitialized()) return;
    py::gil_scoped_acquire gil;
    delete t;
  });
  BlockInfo info(type->name, "python", type->doc);
  for (const auto& [name, fallback] : type->parameters) {
    if (py::isinstance<py::bool_>(fallback)) info.param(ParamSpec::boolean(name, fallback.cast<bool>(), "a bool"));
    else if (py::isinstance<py::str>(fallback)) info.param(ParamSpec::string(name, fallback.cast<std::string>(), "a string"));
    else {
      py::object plain = py::module_::import("numpy").attr("asarray")(fallback, "float64");
      info.param(ParamSpec::matrix(name, json_of(plain), "a number or an array"));
    }
  }
  for (const auto& port : type->inputs) info.input(port.first, port_doc(port));
  for (const auto& port : type->outputs) info.output(port.first, port_doc(port));
  info.make = [type](const Params& params) -> std::unique_ptr<Block> { return std::make_unique<PythonBlock>(params, type); };
  return info;
}

}  // namespace blockrun::python

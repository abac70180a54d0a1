// Block types written in Python (docs/python.md#blocks-written-in-python): one C++ block type whose
// equations call the Python class's methods, holding the GIL only inside each call.
#pragma once

#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/registry.hpp"

namespace blockrun::python {

// A port as the class declares it: its name and, if given, its size (rows, columns).
using PortSpec = std::pair<std::string, std::optional<std::pair<int, int>>>;

// What blockrun.register read from a class (the Python layer checks and normalises it).
struct PythonBlockType {
  std::string name;
  std::string doc;
  pybind11::object cls;
  std::vector<PortSpec> inputs, outputs;
  std::vector<std::pair<std::string, pybind11::object>> parameters;  // name, default
  std::vector<double> states;           // continuous: every initial value, in order
  std::vector<double> discrete_states;  // discrete: likewise
  std::vector<std::string> feedthrough; // the inputs output() reads
};

// The registry entry of such a type: its ports, parameters (their defaults' kinds: a bool, a
// string, else a number or an array) and doc, and a `make` that builds the block.
BlockInfo python_block_info(PythonBlockType type);

}  // namespace blockrun::python

// What the sweep tests share: a small diagram whose logs are worked out by hand, a sweep of it
// with random parameters and a random source, and file helpers.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/support.hpp"

namespace blockrun::sweep_test {

// Logs a = t and b = max(g*t, lo) at t = 0, 0.25, ..., 1 (log), q0 (log_q) and a normal draw of
// standard deviation `noise` at each step (log_r).
inline constexpr const char* kToyDiagram = R"({
  "blockrun": 1, "name": "toy", "simulation": {"dt": 0.25, "t_final": 1},
  "parameters": {"g": -2, "lo": -10, "q0": [0, 0], "noise": 0},
  "blocks": [
    {"name": "clock", "type": "Clock"},
    {"name": "scaled", "type": "Gain", "params": {"gain": "$g"}},
    {"name": "sat", "type": "Saturation", "params": {"lower": "$lo", "upper": 100}},
    {"name": "both", "type": "Mux"},
    {"name": "log", "type": "ToWorkspace", "params": {"labels": ["a", "b"]}},
    {"name": "q", "type": "Constant", "params": {"value": "$q0"}},
    {"name": "log_q", "type": "ToWorkspace", "params": {"labels": ["q1", "q2"]}},
    {"name": "rnd", "type": "RandomNumber", "params": {"std": "$noise"}},
    {"name": "log_r", "type": "ToWorkspace", "params": {"labels": ["r"]}}
  ],
  "links": [
    {"from": "clock", "to": ["scaled", "both.in1"]},
    {"from": "scaled", "to": "sat"},
    {"from": "sat", "to": "both.in2"},
    {"from": "both", "to": "log"},
    {"from": "q", "to": "log_q"},
    {"from": "rnd", "to": "log_r"}
  ]
})";

// 2 grid points x 3 draws: g, then q0 (a vector) and noise drawn, and the random source's draws
// depending on each case's seed.
inline constexpr const char* kNoisySweep = R"({"blockrun_sweep": 1, "diagram": "toy.json",
  "grid": {"g": [-1, -2]},
  "random": {"cases": 3, "seed": 11, "params": {"q0": {"uniform": [[0, 0], [1, 1]]}, "noise": {"uniform": [0.5, 1.5]}}},
  "metrics": {"r_rms": {"log": "log_r", "reduce": "rms"}, "q_final": {"log": "log_q", "reduce": "final", "columns": ["q1"]}},
  "keep_logs": true})";

inline std::string read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace blockrun::sweep_test

#include "blocks/pictures/diagram_drawing.hpp"

#include <algorithm>
#include <cstdio>
#include <cerrno>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "engine/error.hpp"
#include "engine/names.hpp"
#include "engine/compile/program.hpp"
#include "blocks/pictures/external_programs.hpp"

namespace fs = std::filesystem;

namespace blockrun {

using pictures::require_program;
using pictures::run_program;
using pictures::expect_written_to_end;
using pictures::TempDir;

namespace {

struct Ports {
  std::vector<std::string> in, out;
};

bool is_rule(const std::string& name) {
  return name.find("..") != std::string::npos || name.find('<') != std::string::npos || name.find(' ') != std::string::npos;
}

bool is_number(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

// A record field's text: Graphviz record labels treat {}|<> and quotes specially.
std::string record_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string("{}|<>\"\\").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

// Text a user wrote, for dot_quoted: its backslashes doubled, so that "a\\" (a name ending in a
// backslash) does not escape the closing quote of dot's string.
std::string dot_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string dot_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {  // backslashes stay: record labels and \n line breaks are made by the caller
    if (c == '"') out += '\\';
    out += c == '\0' ? ' ' : c;  // a NUL (a diagram's name may hold one) would end dot's input
  }
  return out + "\"";
}

// A block's fill: one colour per family of the standard library (docs/blocks.md), and one for
// every other family (a user's own block types).
std::string family_colour(const std::string& family) {
  static const std::map<std::string, std::string> colours = {
      {"sources", "#e3f4e1"},  {"math", "#f0f0f0"},   {"continuous", "#ebdff7"}, {"discrete", "#fff4d6"},
      {"logic", "#d9f2ef"},    {"lookup", "#fbe2ea"}, {"sinks", "#e1ecf8"},      {"robotics", "#fde3cf"},
      {"structure", "#d9d9d9"}};
  const auto it = colours.find(family);
  return it == colours.end() ? "#f6f1dc" : it->second;
}

// A number in at most 4 significant digits.
std::string label_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// A parameter's value, short: a number, a vector of up to 3 numbers, else the size of the
// matrix ("4×4"); a string (an expression, when the diagram did not compile) up to 24 characters.
std::string parameter_text(const Json& v) {
  if (v.is_number()) return label_number(v.get<double>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    return s.size() <= 24 ? s : s.substr(0, 23) + "…";
  }
  if (!v.is_array() || v.empty()) return "";
  const bool numbers = std::all_of(v.begin(), v.end(), [](const Json& e) { return e.is_number(); });
  if (numbers && v.size() == 1) return label_number(v[0].get<double>());
  if (numbers && v.size() <= 3) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + label_number(v[i].get<double>());
    return out + "]";
  }
  const std::size_t cols = v[0].is_array() ? v[0].size() : 1;
  return std::to_string(v.size()) + "×" + std::to_string(cols);
}

// The parameters a block's label shows, by type: `always` ones even at their defaults (what the
// block does), the others only when the diagram gives them.
struct KeyParam {
  const char* name;
  bool always;
};
const std::vector<KeyParam>& key_params(const std::string& type) {
  static const std::map<std::string, std::vector<KeyParam>> table = {
      {"Sum", {{"signs", true}}},
      {"Gain", {{"gain", true}}},
      {"Product", {{"ops", true}}},
      {"Constant", {{"value", true}}},
      {"DiscreteIntegrator", {{"gain", false}, {"initial", false}}},
      {"UnitDelay", {{"initial", false}}},
      {"Integrator", {{"initial", false}}},
      {"Delay", {{"length", true}, {"initial", false}}},
      {"TransportDelay", {{"delay", true}}},
      {"Saturation", {{"lower", false}, {"upper", false}}},
      {"MathFunction", {{"function", true}}},
      {"MinMax", {{"function", true}}},
      {"RelationalOperator", {{"operator", true}}},
      {"LogicalOperator", {{"operator", true}}},
      {"Switch", {{"criterion", false}, {"threshold", false}}},
      {"Fcn", {{"expression", true}}}};
  static const std::vector<KeyParam> none;
  const auto it = table.find(type);
  return it == table.end() ? none : it->second;
}

// A long line broken at spaces into lines of about `width` characters, joined by Graphviz's \n.
std::string wrapped(const std::string& text, std::size_t width) {
  std::string out, line, word;
  std::stringstream words(text);
  while (words >> word) {
    for (char& c : word)
      if (c == '\\' || c == '"') c = ' ';
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      out += (out.empty() ? "" : "\\n") + line;
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out += (out.empty() ? "" : "\\n") + line;
  return out;
}

class DiagramDrawer {
 public:
  DiagramDrawer(const Registry& registry, const Program* program) : registry_(registry), program_(program) {}

  std::string dot(const Diagram& model) {
    out_ << "digraph " << dot_quoted(dot_text(model.name)) << " {\n"
         << "  rankdir=LR; newrank=true; nodesep=0.25; ranksep=0.5; bgcolor=white;\n"
         << "  label=" << dot_quoted(dot_text(model.name) + (model.description.empty() ? "" : "\\n" + wrapped(model.description, 110)))
         << "; labelloc=t; fontname=\"DejaVu Sans\"; fontsize=14;\n"
         << "  node [shape=record, fontname=\"DejaVu Sans\", fontsize=10, style=filled, fillcolor=white];\n"
         << "  edge [fontname=\"DejaVu Sans\", fontsize=9, arrowsize=0.7, color=\"#404040\"];\n";
    collect(model, "");
    diagram(model, "", "  ");
    out_ << "}\n";
    return out_.str();
  }

 private:
  // Which ports each block has: the compiled block's own (when the diagram compiles), else the
  // type's fixed port names, plus every port the links name.
  void collect(const Diagram& model, const std::string& prefix) {
    for (const auto& b : model.blocks) {
      const std::string path = prefix + b.name;
      if (b.subsystem) {
        collect(*b.subsystem, path + "/");
        continue;
      }
      Ports& p = ports_[path];
      const ProgramBlock* compiled = program_ ? program_->find(path) : nullptr;
      if (compiled) {
        for (int i = 0; i < compiled->block->input_count(); ++i) p.in.push_back(compiled->block->input_port(i).name);
        for (int i = 0; i < compiled->block->output_count(); ++i) p.out.push_back(compiled->block->output_port(i).name);
      } else if (const BlockInfo* info = registry_.find(b.type)) {
        for (const auto& d : info->inputs)
          if (!is_rule(d.name)) p.in.push_back(d.name);
        for (const auto& d : info->outputs)
          if (!is_rule(d.name)) p.out.push_back(d.name);
      }
    }
    for (const auto& link : model.links) {
      add_ref(model, prefix, link.from, false);
      for (const auto& to : link.to) add_ref(model, prefix, to, true);
    }
  }

  // The port a reference names on a plain block ("" = the only one, "2" = the second).
  std::string resolve(const std::string& path, const std::string& port, bool input) {
    auto& list = input ? ports_[path].in : ports_[path].out;
    if (port.empty()) return list.empty() ? (input ? "in" : "out") : list.front();
    if (is_number(port)) {
      const std::size_t i = std::stoul(port);
      if (i >= 1 && i <= list.size()) return list[i - 1];
      return (input ? "in" : "out") + port;
    }
    return port;
  }

  void add_ref(const Diagram& model, const std::string& prefix, const PortRef& ref, bool input) {
    const DiagramBlock* b = model.find_block(ref.block());
    if (!b || b->subsystem) return;
    const std::string path = prefix + std::string(ref.block());
    const std::string name = resolve(path, std::string(ref.port()), input);
    auto& list = input ? ports_[path].in : ports_[path].out;
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  }

  // An enabled subsystem (docs/diagram-format.md#48-simulinks-common-blocks) is drawn with a node for its enable port inside its cluster.
  static bool enabled(const DiagramBlock& b) {
    const Json& params = b.params;
    return params.is_object() && params.contains("enable") && params["enable"].is_boolean() &&
           params["enable"].get<bool>();
  }
  static std::string enable_node(const std::string& path) { return path + "/:enable"; }  // no block is named so

  // The node and record field a link end attaches to. A subsystem's port is its Inport or Outport
  // block inside the cluster.
  std::string endpoint(const Diagram& model, const std::string& prefix, const PortRef& ref, bool input) {
    const DiagramBlock* b = model.find_block(ref.block());
    const std::string path = prefix + std::string(ref.block());
    const std::string port(ref.port());
    if (b && b->subsystem && input && port == "enable" && enabled(*b)) return dot_quoted(enable_node(path)) + ":w";
    if (b && b->subsystem) {
      const StructureRole want = input ? StructureRole::Inport : StructureRole::Outport;
      std::vector<const DiagramBlock*> candidates;
      for (const auto& inner : b->subsystem->blocks) {
        const BlockInfo* info = registry_.find(inner.type);
        if (info && info->role == want) candidates.push_back(&inner);
      }
      const DiagramBlock* hit = nullptr;
      if (port.empty() && !candidates.empty()) hit = candidates.front();
      else if (is_number(port) && std::stoul(port) >= 1 && std::stoul(port) <= candidates.size())
        hit = candidates[std::stoul(port) - 1];
      else
        for (const DiagramBlock* c : candidates)
          if (c->port_name() == port) hit = c;
      if (hit) return dot_quoted(path + "/" + hit->name) + (input ? ":w" : ":e");
      return dot_quoted(path);
    }
    const std::string name = resolve(path, port, input);
    const auto& list = input ? ports_[path].in : ports_[path].out;
    const auto it = std::find(list.begin(), list.end(), name);
    if (it == list.end()) return dot_quoted(path);
    return dot_quoted(path) + ":" + (input ? "i" : "o") + std::to_string(it - list.begin()) + (input ? ":w" : ":e");
  }

  void diagram(const Diagram& model, const std::string& prefix, const std::string& indent) {
    for (const auto& b : model.blocks) {
      if (b.subsystem) subsystem_cluster(b, prefix + b.name, indent);
      else block_node(model, b, prefix + b.name, indent);
    }
    for (const auto& link : model.links) {
      const std::string from = endpoint(model, prefix, link.from, false);
      for (const auto& to : link.to) out_ << indent << from << " -> " << endpoint(model, prefix, to, true) << ";\n";
    }
  }

  void subsystem_cluster(const DiagramBlock& b, const std::string& path, const std::string& indent) {
    out_ << indent << "subgraph " << dot_quoted("cluster_" + path) << " {\n"
         << indent << "  label=" << dot_quoted(b.name + " (Subsystem)" + (b.sample_time ? "\\nTs = " + sample_time_text(*b.sample_time, nullptr) : "")) << "; style=\"rounded,filled\"; fillcolor=\"#f6f6f6\"; "
         << "color=\"#909090\"; fontsize=11;\n";
    diagram(*b.subsystem, path + "/", indent + "  ");
    if (enabled(b))
      out_ << indent << "  " << dot_quoted(enable_node(path)) << " [label=" << dot_quoted("enable\\n(Enable port)")
           << ", fillcolor=\"#d9d9d9\", style=\"rounded,filled\"];\n";
    out_ << indent << "}\n";
  }

  // A block as a record: its inputs on the left, name and type in the middle, outputs on the
  // right. An Inport shows no inputs, an Outport no outputs.
  void block_node(const Diagram& model, const DiagramBlock& b, const std::string& path, const std::string& indent) {
    const BlockInfo* info = registry_.find(b.type);
    const StructureRole role = info ? info->role : StructureRole::None;
    const bool port_block = role == StructureRole::Inport || role == StructureRole::Outport;
    const Ports& p = ports_[path];
    std::string label = "{";
    if (role != StructureRole::Inport && !p.in.empty()) label += "{" + port_fields(p.in, 'i') + "}|";
    const std::string type = port_block ? b.type + " '" + b.port_name() + "'" : b.type;
    label += record_text(b.name) + "\\n" + record_text("(" + type + ")");
    for (const std::string& line : parameter_lines(model, b, program_ ? program_->find(path) : nullptr))
      label += "\\n" + record_text(line);
    if (role != StructureRole::Outport && !p.out.empty()) label += "|{" + port_fields(p.out, 'o') + "}";
    label += "}";
    const std::string colour = family_colour(info ? info->family : "");
    out_ << indent << dot_quoted(path) << " [label=" << dot_quoted(label) << ", fillcolor=" << dot_quoted(colour);
    if (port_block) out_ << ", style=\"rounded,filled\"";
    out_ << "];\n";
  }

  // The label's lines below the name and type: the key parameters ("gain = 1000", "gain = 4×4",
  // resolved when the diagram compiled, as written otherwise) and the block's own sample time.
  std::vector<std::string> parameter_lines(const Diagram& model, const DiagramBlock& b, const ProgramBlock* compiled) const {
    const Json resolved = compiled ? compiled->block->params().to_json() : Json();
    const Json written = model.params_of(b);
    std::vector<std::string> parts;
    for (const KeyParam& key : key_params(b.type)) {
      const bool given = written.is_object() && written.contains(key.name);
      if (!given && !key.always) continue;
      const Json* value = nullptr;
      if (resolved.contains(key.name)) value = &resolved[key.name]["value"];
      else if (given) value = &written[key.name];
      const std::string text = value ? parameter_text(*value) : "";
      if (!text.empty()) parts.push_back(std::string(key.name) + " = " + text);
    }
    if (b.sample_time) parts.push_back("Ts = " + sample_time_text(*b.sample_time, compiled));
    // A few to a line, about 28 characters.
    std::vector<std::string> lines;
    for (const std::string& part : parts) {
      if (!lines.empty() && lines.back().size() + 2 + part.size() <= 28) lines.back() += ", " + part;
      else lines.push_back(part);
    }
    return lines;
  }

  // A sample time in seconds, as the compiled block runs it ("0.01", "[0.03, 0.01]" with an
  // offset), or as written when the diagram did not compile.
  std::string sample_time_text(const Json& written, const ProgramBlock* compiled) const {
    if (!compiled) return written.is_string() ? written.get<std::string>() : parameter_text(written);
    const double period = static_cast<double>(compiled->period_steps) * program_->dt();
    const double offset = static_cast<double>(compiled->offset_steps) * program_->dt();
    return compiled->offset_steps ? "[" + label_number(period) + ", " + label_number(offset) + "]" : label_number(period);
  }

  // "<i0> u|<i1> v": one record field per port, named i0, i1, ... (o0, o1, ... for outputs).
  static std::string port_fields(const std::vector<std::string>& ports, char side) {
    std::string fields;
    for (std::size_t i = 0; i < ports.size(); ++i) {
      if (i) fields += '|';
      fields += '<';
      fields += side;
      fields += std::to_string(i) + "> " + record_text(ports[i]);
    }
    return fields;
  }

  const Registry& registry_;
  const Program* program_;
  std::map<std::string, Ports> ports_;
  std::ostringstream out_;
};

}  // namespace

std::string diagram_dot(const Diagram& model, const Registry& registry, const Program* program) {
  DiagramDrawer drawer(registry, program);
  return drawer.dot(model);
}

namespace {

// The compiled diagram knows every block's exact ports; a diagram that does not compile is still
// drawn, with the ports its links name.
std::optional<Program> compiled_or_none(const Diagram& model, const Registry& registry) {
  try {
    if (model.simulation) return compile(model, registry);
  } catch (const Error&) {
  }
  return std::nullopt;
}

// Writes the dot text into a fresh folder and runs dot there with `args` (file names relative
// to that folder or absolute); `then` reads what it wrote before the folder goes.
template <class Then>
void run_dot(const fs::path& dot, const std::string& text, const std::vector<std::vector<std::string>>& runs,
             const std::string& what, Then then) {
  TempDir tmp;
  {
    errno = 0;
    std::ofstream file(tmp.path() / "diagram.dot");
    file << text;
    file.close();
    if (!file) throw write_failure((tmp.path() / "diagram.dot").string(), "the diagram's graph", errno);
  }
  for (auto args : runs) {
    args.push_back("diagram.dot");
    run_program(dot, args, tmp.path(), what);
  }
  then(tmp.path());
}

}  // namespace

fs::path draw_diagram(const Diagram& model, const Registry& registry, const fs::path& out_dir) {
  const fs::path dot = require_program("dot", "graphviz", "--draw");
  const std::optional<Program> program = compiled_or_none(model, registry);
  fs::create_directories(out_dir);
  // The name may say anything; the files are in DIR whatever it says
  // (docs/diagram-format.md#what-a-diagram-reads-and-writes).
  const std::string stem = file_name_of(model.name);
  const fs::path svg = fs::absolute(out_dir / (stem + ".svg"));
  const fs::path png = fs::absolute(out_dir / (stem + ".png"));
  try {
    run_dot(dot, diagram_dot(model, registry, program ? &*program : nullptr),
            {{"-Tsvg", "-o", svg.string()}, {"-Tpng", "-Gdpi=96", "-o", png.string()}}, "the diagram '" + model.name + "'",
            [&](const fs::path&) {
              for (const fs::path& picture : {svg, png}) expect_written_to_end(picture, "the diagram's picture");
            });
  } catch (const Error& e) {
    // dot stops with "gvwrite_no_z problem" when the disk is full: say that instead.
    if (e.kind() != Error::Kind::RunFailed)
      for (const fs::path& picture : {svg, png})
        if (fs::exists(picture) && !pictures::written_to_end(picture) && pictures::why_cut_short(picture) != 0)
          throw write_failure(picture.string(), "the diagram's picture", pictures::why_cut_short(picture));
    throw;
  }
  return out_dir / (stem + ".svg");
}

std::string diagram_svg(const Diagram& model, const Registry& registry, const Program& program) {
  fs::path dot;
  try {
    dot = require_program("dot", "graphviz", "the report's diagram");
  } catch (const Error&) {
    return "";  // the page lists the blocks instead
  }
  std::string svg;
  run_dot(dot, diagram_dot(model, registry, &program), {{"-Tsvg", "-o", "diagram.svg"}}, "the report's diagram",
          [&](const fs::path& dir) {
            std::ifstream in(dir / "diagram.svg");
            std::stringstream ss;
            ss << in.rdbuf();
            svg = ss.str();
          });
  const auto start = svg.find("<svg");  // without the XML prolog and doctype: inline SVG
  return start == std::string::npos ? "" : svg.substr(start);
}

}  // namespace blockrun

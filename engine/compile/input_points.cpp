#include "engine/compile/input_points.hpp"

#include <algorithm>

#include "engine/compile/flat_diagram.hpp"
#include "engine/compile/program.hpp"

namespace blockrun {

void InputPoint::infer_sizes(SizeContext& sizes) { sizes.set_output(0, sizes.input(0)); }

void InputPoint::initialize() {
  const auto n = static_cast<std::size_t>(input_size(0).count());
  if (du_.size() != n) du_.assign(n, 0.0);  // a du set before the run (an operating point's inputs) stays
}

int InputPoint::element_count() const { return input_size(0).count(); }

void InputPoint::output(const Step&) {
  const ConstSignal u = in(0);
  Signal y = out(0);
  const double* du = du_.data();
  for (Eigen::Index i = 0, n = u.size(); i < n; ++i) y.data()[i] = u.data()[i] + du[i];
}

std::string input_point_path(const SignalPoint& point) { return point.block + "#du." + std::to_string(point.port); }

namespace {

std::string dotted(std::string path) {
  std::replace(path.begin(), path.end(), '/', '.');
  return path;
}

std::string slashed(std::string path) {
  std::replace(path.begin(), path.end(), '.', '/');
  return path;
}

Where option_where(const std::string& option) {
  Where w;
  w.field = option;
  return w;
}

Error point_error(const Where& where, const std::string& message, const std::string& hint) { return Error(message, where, hint); }

// The blocks as (path, the block) from either form of the diagram.
template <class Blocks>
SignalPoint find_point(const Blocks& blocks, const std::string& text, const Where& option) {
  const auto block_named = [&](const std::string& path) -> const Block* {
    for (const auto& b : blocks)
      if (b.path == path && b.path.find('#') == std::string::npos) return b.block.get();
    return nullptr;
  };
  const auto port_names = [](const Block& b) {
    std::vector<std::string> names;
    for (int o = 0; o < b.output_count(); ++o) names.push_back(b.output_port(o).name);
    return names;
  };
  // The whole text a block: its first output.
  if (const Block* b = block_named(slashed(text))) {
    if (b->output_count() == 0)
      throw point_error(option, "'" + text + "' (" + b->type() + ") has no output", "name a block with an output, BLOCK or BLOCK.PORT");
    return {slashed(text), 0, dotted(text) + "." + b->output_port(0).name};
  }
  const auto dot = text.find_last_of('.');
  const std::string block = dot == std::string::npos ? slashed(text) : slashed(text.substr(0, dot));
  const Block* b = dot == std::string::npos ? nullptr : block_named(block);
  if (!b) {
    std::vector<std::string> paths;
    for (const auto& x : blocks)
      if (x.path.find('#') == std::string::npos && x.block->output_count() > 0) paths.push_back(dotted(x.path));
    const std::string wanted = dotted(dot == std::string::npos ? text : text.substr(0, dot));
    const std::string hint = !nearest(wanted, paths).empty() ? did_you_mean(wanted, paths) : did_you_mean(dotted(text), paths);
    throw point_error(option, "no block '" + wanted + "' with an output in the diagram", hint);
  }
  const std::string port = text.substr(dot + 1);
  const std::vector<std::string> names = port_names(*b);
  const auto found = std::find(names.begin(), names.end(), port);
  if (found == names.end())
    throw point_error(option, "'" + dotted(block) + "' (" + b->type() + ") has no output '" + port + "'",
                      did_you_mean(port, names));
  return {block, static_cast<int>(found - names.begin()), dotted(block) + "." + port};
}

}  // namespace

SignalPoint find_signal_point(const FlatDiagram& diagram, const std::string& text, const std::string& option) {
  return find_point(diagram.blocks, text, option_where(option));
}

SignalPoint find_signal_point(const Program& program, const std::string& text, const std::string& option) {
  return find_point(program.blocks(), text, option_where(option));
}

SignalPoint find_signal_point(const Program& program, const std::string& text, const Where& where) {
  return find_point(program.blocks(), text, where);
}

void insert_input_points(FlatDiagram& diagram, const std::vector<std::string>& points,
                         const std::vector<std::pair<std::string, Where>>& file_points, double dt) {
  std::vector<std::string> done;
  std::vector<std::pair<SignalPoint, Where>> wanted;
  for (const std::string& text : points) {
    const SignalPoint point = find_point(diagram.blocks, text, option_where("--input"));
    if (std::find(done.begin(), done.end(), point.name) != done.end())
      throw point_error(option_where("--input"), "'" + point.name + "' is given twice", "name each input point once");
    done.push_back(point.name);
    wanted.emplace_back(point, option_where("--input"));
  }
  // An operating point's inputs: a signal also given above is that one point (its value the file's).
  const std::size_t given = done.size();
  for (const auto& [text, where] : file_points) {
    const SignalPoint point = find_point(diagram.blocks, text, where);
    const auto seen = std::find(done.begin(), done.end(), point.name);
    if (seen != done.end() && seen - done.begin() < static_cast<std::ptrdiff_t>(given)) continue;
    if (seen != done.end())
      throw point_error(where, "'" + point.name + "' is named twice among the operating point's inputs", "name each signal once");
    done.push_back(point.name);
    wanted.emplace_back(point, where);
  }
  for (const auto& [point, where] : wanted) {
    int source = -1;
    for (std::size_t b = 0; b < diagram.blocks.size(); ++b)
      if (diagram.blocks[b].path == point.block) source = static_cast<int>(b);
    for (const FlatGroup& g : diagram.groups)
      if (source >= g.gate && source < g.end)
        throw point_error(where, "'" + point.name + "' is inside the enabled or triggered subsystem of '" +
                                         diagram.blocks[g.gate].path + "', where input points are not supported",
                          "put the point on a signal outside the subsystem (the subsystem's input or output)");
    const int added = static_cast<int>(diagram.blocks.size());
    for (FlatBlock& f : diagram.blocks)
      for (auto& s : f.sources)
        if (s.first == source && s.second == point.port) s = {added, 0};
    FlatBlock flat;
    flat.block = std::make_unique<InputPoint>(Params(input_point_path(point), "InputPoint", diagram.blocks[source].where()));
    flat.path = input_point_path(point);
    flat.type = "InputPoint";
    BlockAccess::set_period(*flat.block, dt);
    flat.sources = {{source, point.port}};
    flat.output_sizes.assign(1, Size{});
    diagram.blocks.push_back(std::move(flat));
  }
}

InputPoint* find_input_point(Program& program, const SignalPoint& point) {
  const std::string path = input_point_path(point);
  for (ProgramBlock& b : program.blocks())
    if (b.path == path) return dynamic_cast<InputPoint*>(b.block.get());
  return nullptr;
}

}  // namespace blockrun

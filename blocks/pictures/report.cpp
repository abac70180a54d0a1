#include "blocks/pictures/report.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "engine/error.hpp"
#include "engine/compile/program.hpp"
#include "blocks/pictures/diagram_drawing.hpp"
#include "blocks/pictures/thinning.hpp"

namespace fs = std::filesystem;

namespace blockrun::report {

namespace {

// 6 significant digits, written by nlohmann-json as the shortest text that reads back the same.
Json short_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return std::strtod(buf, nullptr);
}

std::string dotted(std::string path) {
  std::replace(path.begin(), path.end(), '/', '.');
  return path;
}

Json size_json(Size s) { return Json::array({s.rows, s.cols}); }

Json block_json(const ProgramBlock& pb, const Program& program, const Registry& registry, const LogBook& logs) {
  const Block& b = *pb.block;
  Json j;
  j["path"] = pb.path;
  j["type"] = pb.type;
  const BlockInfo* info = registry.find(pb.type);
  j["family"] = info ? info->family : "";
  if (!pb.where().file.empty())
    j["where"] = pb.where().file + (pb.where().line > 0 ? ":" + std::to_string(pb.where().line) : "");
  // Parameters in the order the type declares them, with their one-line docs.
  const Json resolved = b.params().to_json();
  Json params = Json::array();
  if (info) {
    for (const auto& spec : info->params) {
      if (!resolved.contains(spec.name)) continue;
      const Json& r = resolved[spec.name];
      params.push_back({{"name", spec.name}, {"value", r["value"]}, {"given", r["given"]}, {"doc", spec.doc}});
    }
  }
  for (const auto& item : resolved.items()) {
    const std::string& name = item.key();  // not a structured binding: clang 14 cannot capture one
    const Json& r = item.value();
    const bool listed = std::any_of(params.begin(), params.end(), [&](const Json& p) { return p["name"] == name; });
    if (!listed) params.push_back({{"name", name}, {"value", r["value"]}, {"given", r["given"]}, {"doc", ""}});
  }
  j["params"] = params;
  Json inputs = Json::array();
  for (int i = 0; i < b.input_count(); ++i) {
    Json in{{"name", b.input_port(i).name}, {"size", size_json(BlockAccess::input_size(b, i))}};
    if (i < static_cast<int>(pb.sources.size()) && pb.sources[i].first >= 0) {
      const ProgramBlock& src = program.blocks()[pb.sources[i].first];
      in["from"] = src.path + "." + src.block->output_port(pb.sources[i].second).name;
    }
    inputs.push_back(in);
  }
  j["inputs"] = inputs;
  Json outputs = Json::array();
  for (int i = 0; i < b.output_count(); ++i)
    outputs.push_back({{"name", b.output_port(i).name}, {"size", size_json(BlockAccess::output_size(b, i))}});
  j["outputs"] = outputs;
  j["period"] = short_number(static_cast<double>(pb.period_steps) * program.dt());
  j["offset"] = short_number(static_cast<double>(pb.offset_steps) * program.dt());
  j["state"] = b.has_state();
  if (b.is_sink() && logs.find(dotted(pb.path))) j["log"] = dotted(pb.path);
  return j;
}

}  // namespace

Json thinned_log(const Eigen::MatrixXd& log, bool log_scale, long max_points) {
  const long rows = log.rows();
  const long cols = log.cols() - 1;
  Eigen::MatrixXd y = log.rightCols(std::max(0L, cols));
  if (log_scale)
    for (long c = 0; c < cols; ++c)
      for (long r = 0; r < rows; ++r) {
        const double v = y(r, c);
        y(r, c) = (std::isfinite(v) && v != 0) ? std::abs(v) : std::nan("");
      }
  std::vector<long> keep;
  for (long c = 0; c < cols; ++c) {
    const auto idx = pictures::thin_indices(y.col(c), max_points);
    keep.insert(keep.end(), idx.begin(), idx.end());
  }
  if (cols == 0)
    for (long r = 0; r < rows; ++r) keep.push_back(r);
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  Json t = Json::array();
  Json series = Json::array();
  for (long r : keep) t.push_back(short_number(log(r, 0)));
  for (long c = 0; c < cols; ++c) {
    Json s = Json::array();
    for (long r : keep) s.push_back(short_number(y(r, c)));
    series.push_back(std::move(s));
  }
  return Json{{"t", std::move(t)}, {"y", std::move(series)}};
}

Json arm_json(const pictures::ArmMotion& motion) {
  // Positions to 0.01 mm, joint values to 6 digits: the page stays small, the picture exact.
  auto mm = [](double v) { return std::round(v * 1e5) / 1e5; };
  auto put = [&](Json& list, const Eigen::Vector3d& p) {
    for (int k = 0; k < 3; ++k) list.push_back(mm(p[k]));
  };
  Json t = Json::array(), q = Json::array(), links = Json::array(), joints = Json::array(), ee = Json::array();
  for (const pictures::ArmPose& pose : motion.poses) {
    t.push_back(std::round(pose.t * 1e6) / 1e6);
    Json row = Json::array();
    for (double v : pose.q) row.push_back(short_number(v));
    q.push_back(std::move(row));
    Json l = Json::array(), m = Json::array();
    for (const auto& p : pose.links) put(l, p);
    for (const auto& p : pose.joints) put(m, p);
    links.push_back(std::move(l));
    joints.push_back(std::move(m));
    put(ee, pose.end_effector);
  }
  Json types = Json::array();
  for (bool prismatic : motion.prismatic) types.push_back(prismatic ? "prismatic" : "revolute");
  Json base = Json::array();
  put(base, motion.base_foot);
  put(base, motion.base);
  Json desired = Json::array();
  const std::size_t rows = motion.desired.size();
  const std::size_t stride = std::max<std::size_t>(1, (rows + 1999) / 2000);
  for (std::size_t k = 0; k < rows; k += stride) put(desired, motion.desired[k]);
  if (rows > 0 && (rows - 1) % stride != 0) put(desired, motion.desired.back());
  return Json{{"name", motion.name},     {"robot", motion.robot}, {"fps", motion.fps},       {"trace", motion.trace},
              {"joint_types", types},    {"t", t},                {"q", q},                  {"links", links},
              {"joints", joints},        {"ee", ee},              {"base", base},            {"desired", desired}};
}

Json report_data(const Diagram& diagram, const Registry& registry, const Simulator& simulator,
                 const RunResult& result) {
  const Program& program = simulator.program();
  const LogBook& logs = simulator.logs();
  Json data;
  data["kind"] = "report";
  data["name"] = diagram.name;
  data["description"] = diagram.description;
  data["file"] = program.file();
  Json run;
  run["dt"] = program.dt();
  run["t_start"] = program.t_start();
  run["t_final"] = program.t_final();
  run["steps"] = program.steps() + 1;
  run["steps_run"] = result.steps_run;
  run["seconds"] = short_number(result.seconds);
  run["completed"] = result.completed;
  if (result.failure) run["failure"] = result.failure->what();
  data["run"] = run;
  data["svg"] = diagram_svg(diagram, registry, program);

  Json blocks = Json::array();
  Json arms = Json::array();
  for (const ProgramBlock& pb : program.blocks()) {
    blocks.push_back(block_json(pb, program, registry, logs));
    if (const auto* source = dynamic_cast<const pictures::ArmMotionSource*>(pb.block.get())) {
      const pictures::ArmMotion motion = source->arm_motion();
      if (!motion.poses.empty()) {
        Json a = arm_json(motion);
        a["block"] = pb.path;
        arms.push_back(std::move(a));
      }
    }
  }
  data["blocks"] = blocks;
  data["arms"] = arms;

  Json plots = Json::array();
  for (const auto& name : logs.names()) {
    const Log& log = logs.get(name);
    Json p;
    p["name"] = name;
    p["labels"] = log.labels();
    p["rows"] = log.rows();
    std::string title = name, type;
    bool log_scale = false;
    for (const ProgramBlock& pb : program.blocks()) {
      if (dotted(pb.path) != name) continue;
      p["block"] = pb.path;
      type = pb.type;
      const Params& params = pb.block->params();
      if (params.has("log_scale")) log_scale = params.boolean("log_scale");
      if (params.has("title") && !params.string("title").empty()) title = params.string("title");
    }
    p["type"] = type;
    p["title"] = title;
    p["log_scale"] = log_scale;
    p["data"] = thinned_log(log.matrix(), log_scale);
    plots.push_back(std::move(p));
  }
  data["plots"] = plots;
  return data;
}

std::string page(const std::string& title, const Json& data, bool plots) {
  std::string json = data.dump();
  // Inside <script>, "</" could end the element early; "<\/" is the same JSON string.
  std::string safe;
  safe.reserve(json.size() + 16);
  for (std::size_t i = 0; i < json.size(); ++i) {
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') safe += "<\\";
    else safe += json[i];
  }
  std::string escaped_title;
  for (char c : title) {
    if (c == '<') escaped_title += "&lt;";
    else if (c == '&') escaped_title += "&amp;";
    else escaped_title += c;
  }
  std::string out;
  out.reserve(safe.size() + 800000);
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += "<title>" + escaped_title + "</title>\n<style>\n";
  if (plots) out += asset("uPlot.min.css");
  out += asset("report.css");
  out += "</style>\n</head>\n<body>\n<div id=\"app\"></div>\n";
  out += "<script type=\"application/json\" id=\"blockrun-data\">";
  out += safe;
  out += "</script>\n";
  out += "<!-- three.js r149 and uPlot 1.6.32, MIT licences: see tools/report/vendor/ in blockrun's sources -->\n";
  if (plots) {
    out += "<script>";
    out += asset("uPlot.iife.min.js");
    out += "</script>\n";
  }
  out += "<script>";
  out += asset("three.min.js");
  out += "</script>\n<script>\n";
  out += asset("report.js");
  out += "</script>\n</body>\n</html>\n";
  return out;
}

namespace {
void write_file(const fs::path& file, const std::string& text) {
  if (!file.parent_path().empty()) fs::create_directories(file.parent_path());
  errno = 0;
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw write_failure(file.string(), "the page", errno);
}
}  // namespace

fs::path write_report(const Diagram& diagram, const Registry& registry, const Simulator& simulator,
                      const RunResult& result, const fs::path& out_dir) {
  const fs::path file = out_dir / "index.html";
  write_file(file, page(diagram.name + " - blockrun report", report_data(diagram, registry, simulator, result), true));
  return file;
}

void write_arm_viewer(const pictures::ArmMotion& motion, const fs::path& file) {
  const Json arm = arm_json(motion);
  Json data;
  data["kind"] = "arm";
  data["name"] = arm.value("name", std::string("arm"));
  data["arms"] = Json::array({arm});
  write_file(file, page(data["name"].get<std::string>() + " - blockrun arm", data, false));
}

}  // namespace blockrun::report

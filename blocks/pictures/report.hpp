// The run as a web page (and ArmAnimation's `format: "html"`, docs/diagram-format.md#44-sinks): `blockrun --report`
// writes DIR/index.html, one self-contained page (scripts, styles and data inside it, so it works
// from file:// with no network): the diagram with clickable blocks, every sink's log as an
// interactive plot and each ArmAnimation's arm in 3-D, all sharing one time cursor.
//
// The page's code is blocks/pictures/report/report.js and report.css; its libraries (three.js, uPlot) are
// vendored minified under tools/report/vendor/. CMake embeds these files in the library
// (tools/cmake/embed_files.cmake), so blockrun needs neither them nor Node at run time.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>

#include "engine/load/diagram.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"
#include "engine/run/simulator.hpp"
#include "blocks/pictures/animation.hpp"

namespace blockrun::report {

// An embedded file of blocks/pictures/report/ by its name ("report.js", "three.min.js"), or "" if none.
std::string_view asset(const char* name);

// At most this many samples per series go into a page (min and max per bucket: spikes stay).
constexpr long kMaxPoints = 2000;

// A log (rows [t, values...]) for the page: {"t": [...], "y": [[...] per column]}, thinned to
// about max_points per series with pictures::thin_indices (the union over the columns, so all
// series share one time axis), numbers to 6 significant digits, non-finite values as null.
// log_scale: |u| is what is thinned and written, and zeros are null (gaps on a log axis).
Json thinned_log(const Eigen::MatrixXd& log, bool log_scale, long max_points = kMaxPoints);

// Everything the page shows of a finished (or failed) run.
Json report_data(const Diagram& diagram, const Registry& registry, const Simulator& simulator,
                 const RunResult& result);

// The page: `data` as JSON inside it, the embedded scripts and styles. `plots`: include uPlot
// (the full report); without it the page is the 3-D viewer alone.
std::string page(const std::string& title, const Json& data, bool plots);

// Writes DIR/index.html; returns its path.
std::filesystem::path write_report(const Diagram& diagram, const Registry& registry, const Simulator& simulator,
                                   const RunResult& result, const std::filesystem::path& out_dir);

// An arm's motion for the page's 3-D viewer: per frame t, q, the links' polyline and the joints'
// positions (flat x, y, z lists), the end effector; the base column and the desired path.
Json arm_json(const pictures::ArmMotion& motion);

// Writes an ArmAnimation's 3-D viewer alone (`format: "html"`) to `file`.
void write_arm_viewer(const pictures::ArmMotion& motion, const std::filesystem::path& file);

}  // namespace blockrun::report

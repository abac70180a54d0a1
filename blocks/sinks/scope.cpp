#include "blocks/sinks/scope.hpp"

namespace blockrun::blocks {

BlockInfo Scope::info() {
  BlockInfo info("Scope", "sinks",
                 "A ToWorkspace that is also drawn when the run ends (by gnuplot, package gnuplot-nox): "
                 "DIR/<name>.png and DIR/<name>.svg next to DIR/<name>.csv (or DIR/<name>.mat with format mat), time on the x axis, one panel per "
                 "component unless `layout` says otherwise, a title, axis labels and a legend. Drawn also after "
                 "a failed run, from what was recorded. Long logs are thinned for drawing to about 4000 points "
                 "per series (the minimum and maximum of each stretch, so spikes stay); the CSV stays complete. "
                 "Without an out dir (the library API without out_dir) it only logs, like ToWorkspace.");
  add_log_params(info);
  info.param(ParamSpec::string("title", nullptr, "the figure's title (default: the block's name)").may_be_absent())
      .param(ParamSpec::json("layout", "panels",
                             "\"panels\": one panel per component, stacked on a shared time axis; \"overlay\": every "
                             "component in one panel; [rows, cols]: a grid of panels filled row by row"))
      .param(ParamSpec::boolean("log_scale", false,
                                "plot |u| on a logarithmic y axis (for tracking errors); zeros and non-finite values "
                                "are left out as gaps"));
  return info;
}

Scope::Scope(const Params& params)
    : ToWorkspace(params), log_scale_(params.boolean("log_scale")), params_(params) {
  title_ = params.has("title") ? params.string("title") : params.block().substr(params.block().rfind('/') + 1);
  layout_json_ = params.json("layout");
  try {
    layout_ = pictures::layout_from_json(layout_json_, 0);
  } catch (const Error& e) {
    throw params.error("layout", e.message(), e.hint());
  }
}

Scope::~Scope() { pictures::forget_drawn(log()); }

void Scope::infer_sizes(SizeContext& sizes) {
  ToWorkspace::infer_sizes(sizes);
  try {
    layout_ = pictures::layout_from_json(layout_json_, static_cast<int>(labels().size()));
  } catch (const Error& e) {
    throw params_.error("layout", e.message(), e.hint());
  }
}

void Scope::start(RunSetup& setup) {
  pictures::forget_drawn(log());
  log_name_ = setup.log_name;
  out_dir_ = setup.pictures ? setup.out_dir : std::nullopt;
  if (out_dir_) pictures::require_program("gnuplot", "gnuplot-nox", "the Scope '" + setup.log_name + "'");
  ToWorkspace::start(setup);
}

void Scope::finish(const RunEnd& end) {
  ToWorkspace::finish(end);
  if (!out_dir_ || !log()) return;
  pictures::PlotStyle style;
  style.title = title_;
  style.labels = labels();
  style.layout = layout_;
  style.log_scale = log_scale_;
  pictures::note_drawn(log());
  if (end.files_written)
    for (const char* type : {".png", ".svg"}) end.files_written->push_back(*out_dir_ / (log_name_ + type));
  // gnuplot runs after the run, beside the other pictures.
  end.later([matrix = log()->matrix(), style, dir = *out_dir_, stem = log_name_] { pictures::draw_plot(matrix, style, dir, stem); });
}

}  // namespace blockrun::blocks

#include "engine/testing/block_harness.hpp"

#include "engine/load/diagram.hpp"
#include "engine/load/json_source.hpp"
#include "engine/compile/resolve.hpp"

namespace blockrun {

namespace {
class FixedSizes final : public SizeContext {
 public:
  FixedSizes(const Block& block, const std::vector<Size>& inputs, std::vector<Size>& outputs,
             std::vector<bool>& set)
      : block_(block), inputs_(inputs), outputs_(outputs), set_(set) {}
  Size input(int i) const override { return inputs_.at(i); }
  bool input_known(int) const override { return true; }
  void set_output(int i, Size s) override {
    outputs_.at(i) = s;
    set_.at(i) = true;
  }
  std::string source_of(int i) const override { return "'test.in" + std::to_string(i + 1) + "'"; }
  Error input_error(int i, const std::string& message, const std::string& hint = {}) const override {
    Where w;
    w.block = block_.path();
    w.type = block_.type();
    w.port = block_.input_port(i).name;
    return Error(message, w, hint);
  }
  Error error(const std::string& message, const std::string& hint = {}) const override {
    Where w;
    w.block = block_.path();
    w.type = block_.type();
    return Error(message, w, hint);
  }

 private:
  const Block& block_;
  const std::vector<Size>& inputs_;
  std::vector<Size>& outputs_;
  std::vector<bool>& set_;
};
}  // namespace

BlockHarness::BlockHarness(const Registry& registry, const std::string& type, const Json& params,
                           std::vector<Size> input_sizes, double period, double dt,
                           const ParameterScope* scope)
    : BlockHarness(registry, type, params, std::move(input_sizes), HarnessOptions{period, dt, scope}) {}

namespace {
// The harness's definitions, read and checked as a diagram's are (a file is read).
std::vector<std::shared_ptr<const Definition>> harness_definitions(const Registry& registry, const Json& sections) {
  if (!sections.is_object())
    throw Error("the harness's definitions must be an object: section -> name -> definition or file");
  std::vector<std::shared_ptr<const Definition>> out;
  for (const auto& [key, entries] : sections.items()) {
    const DefinitionSection* section = registry.find_definitions(key);
    if (!section) {
      std::vector<std::string> keys;
      for (const DefinitionSection& s : registry.definitions()) keys.push_back(s.key);
      throw Error("the registry has no definition section '" + key + "'", {}, did_you_mean(key, keys));
    }
    if (!entries.is_object()) throw Error("the harness's " + key + " must be an object: name -> definition or file");
    for (const auto& [name, value] : entries.items()) {
      Definition d = read_definition(*section, name, value, "", {}, [](const std::string&) { return Where{}; });
      if (!value.is_string()) d.source = "test " + key + "." + name;
      if (section->check) section->check(d);
      out.push_back(std::make_shared<const Definition>(std::move(d)));
    }
  }
  return out;
}
}  // namespace

BlockHarness::BlockHarness(const Registry& registry, const std::string& type, const Json& params,
                           std::vector<Size> input_sizes, const HarnessOptions& options)
    : dt_(options.dt > 0 ? options.dt : options.period) {
  const double period = options.period;
  const BlockInfo& info = registry.get(type);
  ResolveContext context;
  context.scope = options.scope;
  const auto definitions = harness_definitions(registry, options.definitions);
  context.definition = [&definitions](const ParamSpec& spec, const std::string& name) {
    std::vector<std::string> names;
    for (const auto& d : definitions) {
      if (d->section != spec.section) continue;
      if (d->name == name) return d;
      names.push_back(d->name);
    }
    throw Error("unknown " + spec.entry + " '" + name + "'", {},
                names.empty() ? "give the harness its " + spec.section + ": HarnessOptions::definitions" : did_you_mean(name, names));
  };
  block_ = info.make(resolve_params(info, params, "test", {}, context));
  if (static_cast<int>(input_sizes.size()) != block_->input_count())
    throw Error("the harness was given " + std::to_string(input_sizes.size()) + " input sizes for " +
                std::to_string(block_->input_count()) + " inputs");
  BlockAccess::set_period(*block_, period);
  output_sizes_.assign(block_->output_count(), Size{});
  std::vector<bool> set(block_->output_count(), false);
  FixedSizes sizes(*block_, input_sizes, output_sizes_, set);
  block_->infer_sizes(sizes);
  for (int i = 0; i < block_->output_count(); ++i)
    if (!set[i]) throw Error("block did not set the size of output " + block_->output_port(i).name);
  for (int i = 0; i < block_->input_count(); ++i) {
    inputs_.emplace_back(Eigen::MatrixXd::Zero(input_sizes[i].rows, input_sizes[i].cols));
    BlockAccess::bind_input(*block_, i, inputs_.back().data(), input_sizes[i]);
  }
  outputs_.reserve(output_sizes_.size());
  for (int i = 0; i < block_->output_count(); ++i) {
    outputs_.emplace_back(Eigen::MatrixXd::Zero(output_sizes_[i].rows, output_sizes_[i].cols));
    BlockAccess::bind_output(*block_, i, outputs_.back().data(), output_sizes_[i], true);
  }
  const int states = block_->continuous_state_size();
  state_ = Eigen::VectorXd::Zero(states);
  derivative_ = Eigen::VectorXd::Zero(states);
  BlockAccess::bind_continuous_state(*block_, state_.data(), derivative_.data(), states);
  block_->initialize();
}

void BlockHarness::set_input(int i, const Eigen::MatrixXd& value) {
  if (value.rows() != inputs_.at(i).rows() || value.cols() != inputs_.at(i).cols())
    throw Error("harness input " + std::to_string(i) + " is " + Size::of(inputs_[i]).str() + ", given " +
                Size::of(value).str());
  inputs_[i] = value;
}

Eigen::MatrixXd BlockHarness::output() {
  block_->output(current());
  return out(0);
}

void BlockHarness::update() {
  block_->update(current());
  ++k_;
}

Eigen::MatrixXd BlockHarness::step() {
  block_->output(current());
  Eigen::MatrixXd y = outputs_.empty() ? Eigen::MatrixXd() : outputs_[0];
  block_->record(current());
  update();
  return y;
}

Eigen::MatrixXd BlockHarness::out(int i) const { return outputs_.at(i); }

Eigen::VectorXd BlockHarness::derivatives(double t) {
  block_->derivatives({k_, t});
  return derivative_;
}

void BlockHarness::set_state(const Eigen::VectorXd& x) {
  if (x.size() != state_.size())
    throw Error("harness state has " + std::to_string(state_.size()) + " elements, given " + std::to_string(x.size()));
  state_ = x;
}

}  // namespace blockrun

#include "blocks/common/state_size.hpp"

#include <algorithm>

namespace blockrun::blocks {

Eigen::MatrixXd expanded(const Eigen::MatrixXd& value, Size size) {
  if (value.size() == 1) return Eigen::MatrixXd::Constant(size.rows, size.cols, value(0, 0));
  return value;
}

void expand_into(double* out, const Eigen::MatrixXd& value, Size size) {
  if (value.size() == 1) std::fill_n(out, size.count(), value(0, 0));
  else std::copy_n(value.data(), size.count(), out);
}

void expand_into(Eigen::MatrixXd& out, const Eigen::MatrixXd& value, Size size) {
  out.resize(size.rows, size.cols);
  expand_into(out.data(), value, size);
}

std::pair<Size, const char*> common_size(const Params& params,
                                         std::initializer_list<std::pair<const char*, const Eigen::MatrixXd*>> named) {
  const char* sized = nullptr;
  Size size{1, 1};
  for (auto [name, value] : named) {
    if (value->size() == 1) continue;
    if (sized && Size::of(*value) != size)
      throw params.error(name, "is " + Size::of(*value).str() + " but '" + sized + "' is " + size.str(),
                         "give a scalar, which applies to every element, or one value per element");
    if (!sized) sized = name, size = Size::of(*value);
  }
  return {size, sized};
}

void infer_state_size(SizeContext& sizes, const Eigen::MatrixXd& initial,
                      std::initializer_list<const Eigen::MatrixXd*> others, const std::string& initial_note,
                      const std::string& others_note) {
  Size size = Size::of(initial);
  bool known = initial.size() > 1;
  for (const Eigen::MatrixXd* m : others)
    if (!known && m->size() > 1) size = Size::of(*m), known = true;
  if (known) sizes.set_output(0, size);
  if (!sizes.input_known(0)) return;  // asked early, around a loop: asked again with the input
  const Size u = sizes.input(0);
  if (!known) {
    sizes.set_output(0, u);
    return;
  }
  if (u != size)
    throw sizes.input_error(0,
                            "is " + u.str() + " but the integrator's state is " + size.str() +
                                (initial.size() > 1 ? initial_note : others_note),
                            "the input is the state's rate: give it the state's size");
}

void infer_delayed_size(SizeContext& sizes, const Eigen::MatrixXd& initial) {
  const bool known = initial.size() > 1;
  if (known) sizes.set_output(0, Size::of(initial));  // before the input: loop-friendly
  if (!sizes.input_known(0)) return;                  // asked early, around a loop: asked again with the input
  const Size u = sizes.input(0);
  if (!known) return sizes.set_output(0, u);
  if (u != Size::of(initial))
    throw sizes.input_error(0, "is " + u.str() + " but 'initial' is " + Size::of(initial).str(),
                            "the delayed signal has the size of 'initial': give the input the same size, or a "
                            "scalar initial");
}

}  // namespace blockrun::blocks

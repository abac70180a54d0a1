#include "blocks/common/limits.hpp"

#include <algorithm>
#include <limits>

namespace blockrun::blocks {

ParamSpec Limits::lower_spec(const std::string& what) {
  return ParamSpec::matrix("lower", nullptr, "the lower limit of " + what + ": a scalar, or one per element (\"-inf\": "
                                             "none); no limit if left out")
      .may_be_absent()
      .limit();
}

ParamSpec Limits::upper_spec(const std::string& what) {
  return ParamSpec::matrix("upper", nullptr, "the upper limit of " + what + ": a scalar, or one per element (\"inf\": "
                                             "none); no limit if left out")
      .may_be_absent()
      .limit();
}

Limits Limits::read(const Params& params) {
  const double inf = std::numeric_limits<double>::infinity();
  Limits l;
  l.given = params.given("lower") || params.given("upper");
  l.lower = params.given("lower") ? params.matrix("lower") : Eigen::MatrixXd::Constant(1, 1, -inf);
  l.upper = params.given("upper") ? params.matrix("upper") : Eigen::MatrixXd::Constant(1, 1, inf);
  if (l.lower.size() == 0) throw params.error("lower", "is empty", "give a number, or one number per element");
  if (l.upper.size() == 0) throw params.error("upper", "is empty", "give a number, or one number per element");
  for (Eigen::Index i = 0; i < l.lower.size(); ++i)
    if (l.lower(i) == inf)
      throw params.error("lower", "is +inf, which would hold everything at +inf", "no lower limit is \"-inf\", or leave 'lower' out");
  for (Eigen::Index i = 0; i < l.upper.size(); ++i)
    if (l.upper(i) == -inf)
      throw params.error("upper", "is -inf, which would hold everything at -inf", "no upper limit is \"inf\", or leave 'upper' out");
  if (l.lower.size() == 1 || l.upper.size() == 1 || l.lower.size() == l.upper.size()) {
    const Size common = l.lower.size() > 1 ? Size::of(l.lower) : Size::of(l.upper);
    const Eigen::MatrixXd lo = expanded(l.lower, common), hi = expanded(l.upper, common);
    for (Eigen::Index i = 0; i < lo.size(); ++i)
      if (lo(i) > hi(i))
        throw params.error("lower",
                           "is greater than 'upper' (element " + std::to_string(i + 1) + ": " + number_text(lo(i)) +
                               " > " + number_text(hi(i)) + ")",
                           "lower and upper may have been swapped");
  }
  return l;
}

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

}  // namespace blockrun::blocks

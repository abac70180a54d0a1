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
  const Eigen::Index nl = l.lower.size(), nu = l.upper.size();
  if (nl > 1 && nu > 1 && nl != nu)
    throw params.error("upper", "has " + std::to_string(nu) + " elements but 'lower' has " + std::to_string(nl),
                       "give a scalar, which applies to every element, or one value per element");
  const Eigen::Index n = std::max(nl, nu);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double lo = l.lower(nl == 1 ? 0 : i), hi = l.upper(nu == 1 ? 0 : i);
    if (lo > hi)
      throw params.error("lower",
                         (n > 1 ? "element " + std::to_string(i + 1) + ": " : std::string()) + "lower " + number_text(lo) +
                             " is above upper " + number_text(hi),
                         "lower and upper may have been swapped");
  }
  return l;
}

}  // namespace blockrun::blocks

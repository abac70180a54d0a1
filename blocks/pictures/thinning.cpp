#include "blocks/pictures/thinning.hpp"

#include <cmath>
#include <set>

namespace blockrun::pictures {

std::vector<long> thin_indices(const Eigen::Ref<const Eigen::VectorXd>& y, long max_points) {
  const long n = y.size();
  std::vector<long> out;
  if (n <= max_points || max_points < 4) {
    out.resize(n);
    for (long i = 0; i < n; ++i) out[i] = i;
    return out;
  }
  const long buckets = max_points / 2 - 1;
  out.reserve(max_points + 2);
  out.push_back(0);
  for (long b = 0; b < buckets; ++b) {
    const long from = 1 + (n - 2) * b / buckets;
    const long to = 1 + (n - 2) * (b + 1) / buckets;  // exclusive
    long lo = -1, hi = -1, nan = -1;
    for (long i = from; i < to; ++i) {
      if (std::isnan(y[i])) {
        if (nan < 0) nan = i;
        continue;
      }
      if (lo < 0 || y[i] < y[lo]) lo = i;
      if (hi < 0 || y[i] > y[hi]) hi = i;
    }
    std::set<long> keep;
    for (long i : {lo, hi, nan})
      if (i >= 0) keep.insert(i);
    out.insert(out.end(), keep.begin(), keep.end());
  }
  out.push_back(n - 1);
  return out;
}

}  // namespace blockrun::pictures

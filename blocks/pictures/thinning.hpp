// Thinning a long series for drawing: the PNG plots and the report page's plots keep at most
// a few thousand samples per series, and keep the spikes.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace blockrun::pictures {

// Indices of at most ~max_points samples of y (n samples) that keep its shape: all of them when
// n <= max_points, else the first and last and, in each of max_points/2 buckets, the minimum and
// the maximum in time order (NaNs are kept, so gaps stay gaps).
std::vector<long> thin_indices(const Eigen::Ref<const Eigen::VectorXd>& y, long max_points);

}  // namespace blockrun::pictures

#pragma once
// Sample quantiles by linear interpolation between order statistics (Hyndman & Fan type 7,
// numpy's and R's default), shared by the bootstrap intervals and the category summaries.
#include <span>

namespace cytoquake::analysis {

/// The q-quantile (q in [0, 1]) of an ascending sample; NaN for an empty one.
double sorted_quantile(std::span<const double> sorted, double q);

}  // namespace cytoquake::analysis

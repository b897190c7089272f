#pragma once
// The mean and sample standard deviation of values of which some may be undefined: the
// summaries over snapshots, cycles and runs that the reports print.
#include <cstddef>
#include <span>

namespace cytoquake::analysis {

struct MeanSd {
  double mean;    ///< NaN without a defined value
  double sd;      ///< ddof 1; NaN below 2 defined values
  std::size_t n;  ///< defined (non-NaN) values
};

/// Over the values that are not NaN.
MeanSd mean_sd(std::span<const double> x);

}  // namespace cytoquake::analysis

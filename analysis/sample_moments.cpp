#include "analysis/sample_moments.hpp"

#include <cmath>
#include <limits>

namespace cytoquake::analysis {

MeanSd mean_sd(std::span<const double> x) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  std::size_t n = 0;
  for (double v : x)
    if (!std::isnan(v)) s += v, ++n;
  const double m = n ? s / static_cast<double>(n) : kNaN;
  double q = 0.0;
  for (double v : x)
    if (!std::isnan(v)) q += (v - m) * (v - m);
  return {m, n > 1 ? std::sqrt(q / static_cast<double>(n - 1)) : kNaN, n};
}

}  // namespace cytoquake::analysis

#pragma once
// The unweighted least-squares line v = slope u + intercept, shared by the Weibull plot and
// the log-log fits of spectra and semivariograms.
#include <cstddef>
#include <span>

namespace cytoquake::analysis {

struct Line {
  double slope = 0.0, intercept = 0.0;  ///< NaN when undefined (fewer than 2 points, no spread in u)
  std::size_t points = 0;
};

Line fit_line(std::span<const double> u, std::span<const double> v);

}  // namespace cytoquake::analysis

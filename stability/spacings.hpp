#pragma once
// Level-spacing statistics of the soft, delocalised modes (reference study, main text):
// omega_k = sqrt(lambda_k) in increasing order, spacings s_k = omega_{k+1} - omega_k
// normalised by their mean, compared with the Poisson density e^-s and the Wigner-Dyson
// (GOE) surmise (pi/2) s e^{-pi s^2/4}.
#include <cstddef>
#include <span>
#include <vector>

namespace cytoquake::stability {

inline constexpr double kPoissonMeanRatio = 0.38629436111989061;  ///< 2 ln 2 - 1
inline constexpr double kGoeMeanRatio = 0.5307;                   ///< Atas et al., PRL 110, 084101 (2013)

/// Selection of the modes that enter the statistics.
struct SpacingSelection {
  double lambda_min = 0.0;   ///< pN/nm, exclusive (the noise floor tau)
  double lambda_max = 10.0;  ///< pN/nm, exclusive
  double ipr_min = 100.0;    ///< modes with r > ipr_min (delocalised)
};

/// Undefined statistics are NaN, never 0: the distances and the histogram need two spacings
/// (three levels), the mean ratio two consecutive spacings of which one is not zero, and all
/// of them spacings that are not all zero (degenerate levels).
struct SpacingStats {
  std::size_t levels = 0;         ///< selected modes
  std::vector<double> spacings;   ///< normalised to mean 1, in order of omega (levels - 1 of them)
  double ks_poisson = 0.0;        ///< Kolmogorov-Smirnov distance to 1 - e^-s
  double ks_wigner = 0.0;         ///< ... to 1 - e^{-pi s^2 / 4}
  double mean_ratio = 0.0;        ///< < min(s_k, s_k+1) / max(s_k, s_k+1) >
  std::vector<double> histogram;  ///< density per bin over [0, histogram_max) (NaN bins when undefined)
  double histogram_max = 0.0;
};

/// Statistics of already sorted levels `omega`.
SpacingStats spacing_statistics(std::span<const double> omega, std::size_t bins = 30, double histogram_max = 4.0);

/// Selects modes by eigenvalue and IPR, takes omega = sqrt(lambda) and calls the above.
SpacingStats mode_spacing_statistics(std::span<const double> eigenvalues, std::span<const double> ipr,
                                     const SpacingSelection& sel, std::size_t bins = 30, double histogram_max = 4.0);

/// Density-of-states histogram of `values` over [lo, hi) in `bins` equal bins (counts / (n width)).
std::vector<double> density_histogram(std::span<const double> values, double lo, double hi, std::size_t bins);

}  // namespace cytoquake::stability

#pragma once
// Per-snapshot mode measures (reference study, main text and SI): counts of unstable,
// soft and stiff modes, mean IPR of the stable modes, geometric mean of the stable
// eigenvalues above the noise floor. A mean over no mode is undefined: NaN, never 0.
#include <cstddef>
#include <span>

namespace cytoquake::stability {

/// Soft/stiff threshold of the reference study, pN/nm.
inline constexpr double kDefaultStiffThreshold = 40.0;
/// Noise floor = this many times the spectral norm of the Hessian's antisymmetric part
/// (docs/stability.md explains the choice).
inline constexpr double kNoiseFloorFactor = 3.0;

struct ModeCounts {
  std::size_t unstable = 0;            ///< lambda < -tau
  std::size_t soft = 0;                ///< -tau <= lambda < lambda_T
  std::size_t stiff = 0;               ///< lambda >= lambda_T
  double mean_ipr_stable = 0.0;        ///< mean r_k over lambda >= -tau; NaN without a stable mode
  double geometric_mean_stable = 0.0;  ///< exp(mean ln lambda) over lambda > tau, pN/nm; NaN without one
};

/// eigenvalues and ipr in the same order; tau >= 0 the noise floor, lambda_t the stiff threshold.
ModeCounts classify_modes(std::span<const double> eigenvalues, std::span<const double> ipr, double tau,
                          double lambda_t = kDefaultStiffThreshold);

}  // namespace cytoquake::stability

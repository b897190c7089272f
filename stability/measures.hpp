#pragma once
// Per-snapshot mode measures (reference study, main text and SI): counts of unstable,
// soft and stiff modes, mean IPR of the stable modes, geometric mean of the stable
// eigenvalues above the noise floor. A mean over no mode is undefined: NaN, never 0.
#include <cstddef>
#include <cstdint>
#include <span>

namespace cytoquake::stability {

/// Soft/stiff threshold of the reference study, pN/nm.
inline constexpr double kDefaultStiffThreshold = 40.0;
/// Noise floor = this many times the spectral norm of the Hessian's antisymmetric part
/// (docs/stability.md explains the choice).
inline constexpr double kNoiseFloorFactor = 3.0;

/// The counts are of the whole spectrum (unstable, soft, stiff) and of the computed pairs
/// (computed_*); they agree for a full spectrum. The means are over the computed pairs.
struct ModeCounts {
  std::size_t unstable = 0;            ///< lambda < -tau
  std::size_t soft = 0;                ///< -tau <= lambda < lambda_T
  std::size_t stiff = 0;               ///< lambda >= lambda_T
  std::size_t computed_unstable = 0;   ///< the same among the computed eigenpairs
  std::size_t computed_soft = 0;
  std::size_t computed_stiff = 0;
  double mean_ipr_stable = 0.0;        ///< mean r_k over lambda >= -tau; NaN without a stable mode
  double geometric_mean_stable = 0.0;  ///< exp(mean ln lambda) over lambda > tau, pN/nm; NaN without one
};

/// Counts and means of the given eigenpairs (eigenvalues and ipr in the same order; tau >= 0
/// the noise floor, lambda_t the stiff threshold), taken as the whole spectrum: the whole-
/// spectrum counts equal the computed ones. For a partial spectrum, set the whole-spectrum
/// counts from exact_counts.
ModeCounts classify_modes(std::span<const double> eigenvalues, std::span<const double> ipr, double tau,
                          double lambda_t = kDefaultStiffThreshold);

/// Whole-spectrum counts from the numbers of eigenvalues below -tau and below lambda_T of a
/// matrix of `dofs` rows (inertia counts; ModeSet::below). Throws std::invalid_argument when
/// they are inconsistent (below_lambda_t < below_minus_tau or > dofs).
void set_exact_counts(ModeCounts& c, std::int64_t below_minus_tau, std::int64_t below_lambda_t, std::int64_t dofs);

}  // namespace cytoquake::stability

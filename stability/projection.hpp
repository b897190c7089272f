#pragma once
// Projection of the motion between two consecutive minimised configurations onto the modes
// at the earlier one (reference study, SI "Filament displacements"): d is the displacement of
// every bead present in both (a depolymerised bead counts as 0, a new bead is left out; the
// caller builds d in the dof order of the earlier configuration), normalised to unit length.
#include <cstddef>
#include <span>
#include <vector>

#include "stability/hessian.hpp"

namespace cytoquake::stability {

/// The sums over modes are the study's quantities only when the modes hold the whole
/// displacement (a full spectrum: captured_weight = 1 to rounding, kFullCapture); over a
/// partial spectrum they are undefined and NaN, as is a mean over no mode. dHd is exact for
/// any spectrum (it equals lambda_P for a full one).
inline constexpr double kFullCapture = 1e-9;  ///< 1 - captured_weight below this: every mode is there

struct MotionProjection {
  std::vector<double> dk;         ///< d . v_k for every mode given
  double lambda_p = 0.0;          ///< sum_k d_k^2 lambda_k, pN/nm; NaN for a partial spectrum
  double dHd = 0.0;               ///< d^T H d computed directly, pN/nm (exact for any spectrum)
  double captured_weight = 0.0;   ///< sum_k d_k^2 (1 for a full spectrum)
  double n_soft = 0.0;            ///< mean of n_k = d_k^2 / r_k over soft modes (-tau <= lambda < lambda_T); NaN without
  double n_stiff = 0.0;           ///< ... over stiff modes (lambda >= lambda_T); NaN without
  double soft_stiff_ratio = 0.0;  ///< n_soft / n_stiff; NaN when either is NaN or n_stiff is 0
};

/// d: displacement (any length; it is normalised here). vectors: column-major dofs x K unit
/// eigenvectors with their eigenvalues and IPRs. Throws std::invalid_argument for a zero d or
/// mismatched sizes.
MotionProjection project_motion(std::span<const double> d, const BlockHessian& h, std::span<const double> eigenvalues,
                                std::span<const double> ipr, std::span<const double> vectors, double tau,
                                double lambda_t);

}  // namespace cytoquake::stability

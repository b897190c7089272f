#pragma once
// Level-spacing statistics of the soft, delocalised modes, compared with the Poisson density
// e^-s and the Wigner-Dyson (GOE) surmise (pi/2) s e^{-pi s^2/4}, by two recipes
// (docs/stability.md, "Level spacings"):
//  - the study's (reference study, main text): omega_k = sqrt(lambda_k) of the selected
//    modes of the whole network in increasing order, spacings omega_{k+1} - omega_k
//    normalised by their global mean;
//  - per component (cytoquake's default): the same selection without the floppy modes, the
//    levels of each connected component on their own (H is block diagonal: levels of
//    different components do not interact, and identical components give exactly degenerate
//    levels), each spacing unfolded by the local mean of the spacings around it; reported for
//    the largest component and pooled over the components with enough levels.
// The mean ratio of consecutive spacings needs no unfolding (Atas et al. 2013).
#include <cstddef>
#include <cstdint>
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
  std::vector<double> spacings;   ///< normalised (study) or unfolded (per component) spacings
  double ks_poisson = 0.0;        ///< Kolmogorov-Smirnov distance to 1 - e^-s
  double ks_wigner = 0.0;         ///< ... to 1 - e^{-pi s^2 / 4}
  double mean_ratio = 0.0;        ///< < min(s_k, s_k+1) / max(s_k, s_k+1) >
  std::vector<double> histogram;  ///< density per bin over [0, histogram_max) (NaN bins when undefined)
  double histogram_max = 0.0;
};

/// The study's recipe on already sorted levels `omega`.
SpacingStats spacing_statistics(std::span<const double> omega, std::size_t bins = 30, double histogram_max = 4.0);

/// The study's recipe: selects modes by eigenvalue and IPR, takes omega = sqrt(lambda) and
/// calls the above.
SpacingStats mode_spacing_statistics(std::span<const double> eigenvalues, std::span<const double> ipr,
                                     const SpacingSelection& sel, std::size_t bins = 30, double histogram_max = 4.0);

/// The per-component recipe's settings.
struct ComponentSpacingOptions {
  /// Modes with lambda <= floppy_fraction * lambda_T are floppy (rigid-body motions of a
  /// component, hinges): excluded, as are modes within the noise floor.
  double floppy_fraction = 1e-3;
  /// Each spacing is divided by the mean of this many spacings around it (fewer in a smaller
  /// component: all of them).
  std::size_t unfolding_window = 11;
  /// Components with fewer selected levels are left out of the pooled statistics.
  std::size_t min_levels = 8;
};

struct ComponentSpacingStats {
  SpacingStats pooled;                ///< unfolded spacings of every component with >= min_levels levels
  std::size_t pooled_components = 0;  ///< components pooled
  SpacingStats largest;               ///< the component with the most dofs (whatever its number of levels)
  double lambda_floor = 0.0;          ///< pN/nm, max(noise floor, floppy_fraction * lambda_T): levels above it
};

/// The per-component recipe. component[k] is the connected component of mode k (ModeSet),
/// component_dofs[c] the size of component c; sel.lambda_min is the noise floor.
ComponentSpacingStats component_spacing_statistics(std::span<const double> eigenvalues, std::span<const double> ipr,
                                                   std::span<const std::uint32_t> component,
                                                   std::span<const std::size_t> component_dofs,
                                                   const SpacingSelection& sel, double lambda_t,
                                                   const ComponentSpacingOptions& opt = {}, std::size_t bins = 30,
                                                   double histogram_max = 4.0);

/// Spacings divided by the mean of the `window` spacings around each (a window kept inside
/// the sequence); a spacing whose window is all zero is left out. Throws for window 0.
std::vector<double> unfold_by_local_mean(std::span<const double> spacings, std::size_t window);

/// Density-of-states histogram of `values` over [lo, hi) in `bins` equal bins (counts / (n width)).
std::vector<double> density_histogram(std::span<const double> values, double lo, double hi, std::size_t bins);

}  // namespace cytoquake::stability

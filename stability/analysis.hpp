#pragma once
// One configuration's stability analysis, the same for offline (`cytoquake modes`) and
// streaming (`cytoquake simulate --stability`) use: Hessian, the requested spectrum, the
// noise floor, mode counts, level spacings and the density of states; plus the projection
// of the motion to the next configuration onto the modes (matched by stable bead id).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/mechanics/force_field.hpp"
#include "stability/hessian.hpp"
#include "stability/measures.hpp"
#include "stability/modes.hpp"
#include "stability/projection.hpp"
#include "stability/spacings.hpp"
#include "stability/symmetric_eigen.hpp"

namespace cytoquake::stability {

/// Full spectra are dense: without an explicit request, up to this many dofs the full
/// spectrum is computed, above it the kDefaultPartialModes smallest.
inline constexpr std::size_t kMaxFullSpectrumDofs = 6000;
inline constexpr std::int64_t kDefaultPartialModes = 100;
inline constexpr std::size_t kDosBins = 60;

/// The spectrum analysed when none is asked for: the full one up to kMaxFullSpectrumDofs,
/// the kDefaultPartialModes smallest above.
SpectrumRequest default_spectrum(std::size_t dofs);

struct AnalysisOptions {
  HessianOptions hessian;
  std::optional<SpectrumRequest> spectrum;  ///< none: default_spectrum of the matrix
  double lambda_t = kDefaultStiffThreshold;  ///< pN/nm
  SpacingSelection spacing;                  ///< lambda_min is raised to the noise floor
  ComponentSpacingOptions component_spacing;
  std::size_t dos_bins = kDosBins;
  bool keep_vectors = false;  ///< needed for projections
  /// Solve on this process alone, whatever the session's size (snapshots spread over
  /// processes); otherwise the components are shared out among the processes, and those
  /// from distributed_dofs on solved by all of them together.
  bool local = false;
  /// Under MPI: components from this many dofs on are solved by all processes together
  /// (0: SpectrumRequest's defaults).
  std::int64_t distributed_dofs = 0;
};

struct ConfigurationAnalysis {
  BlockHessian hessian;
  SpectrumRequest request;
  ModeSet modes;
  double noise_floor = 0.0;  ///< tau, pN/nm
  ModeCounts counts;
  SpacingSelection spacing_selection;
  ComponentSpacingStats spacing;  ///< per component (the default recipe)
  SpacingStats study_spacing;     ///< the study's recipe
  double dos_lo = 0.0, dos_hi = 0.0;
  std::vector<double> dos;
  double max_residual = 0.0;
  double max_abs_eigenvalue = 0.0;
};

/// Requires an active SlepcSession. Throws SolverError / std::invalid_argument.
ConfigurationAnalysis analyze_configuration(sim::ForceField& ff, std::span<const double> x,
                                            const AnalysisOptions& opt);

/// Displacement from configuration a to configuration b in the dof order of a: beads are
/// matched by id; a bead of a missing from b gets 0, a bead only in b is left out.
std::vector<double> displacement_by_id(std::span<const std::uint64_t> ids_a, std::span<const double> x_a,
                                       std::span<const std::uint64_t> ids_b, std::span<const double> x_b);

/// The projection of the motion a -> b onto the modes of a (analysed with keep_vectors).
/// Returns false (and leaves p alone) when no bead moved.
bool project_to_next(const ConfigurationAnalysis& a, std::span<const std::uint64_t> ids_a,
                     std::span<const double> x_a, std::span<const std::uint64_t> ids_b, std::span<const double> x_b,
                     const AnalysisOptions& opt, MotionProjection& p);

}  // namespace cytoquake::stability

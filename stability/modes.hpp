#pragma once
// Normal modes of a Hessian: the full spectrum, solved block by block over the connected
// components of the bead interaction graph (H is block diagonal over them), merged in
// ascending order.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "stability/hessian.hpp"
#include "stability/symmetric_eigen.hpp"

namespace cytoquake::stability {

struct ModeSet {
  std::vector<double> eigenvalues;       ///< ascending, pN/nm
  std::vector<double> ipr;               ///< r_k of each unit mode (the study's "IPR", 1 to 3N)
  std::vector<double> residuals;         ///< ||H v - lambda v|| / ||H||_F
  std::vector<std::uint32_t> component;  ///< connected component of each mode
  std::size_t num_components = 0;
  std::vector<std::size_t> component_dofs;  ///< size of each component (3 x its beads)
  std::int64_t requested = 0, converged = 0;  ///< unconverged pairs are reported, not dropped
  std::string solver;                         ///< solver(s) used, e.g. "krylovschur/sinvert"
  double seconds = 0.0;
  std::vector<double> vectors;  ///< optional: column-major dofs x modes, global dofs
  /// Exact number of eigenvalues of the whole matrix below each shift asked for
  /// (count_below), whatever part of the spectrum was computed: counted from the spectrum of
  /// every component solved whole, by inertia (Sylvester) for the others.
  std::vector<std::int64_t> below;
};

/// Components up to this many dofs are always solved densely (then the request's part is
/// selected): an iterative solver's set-up costs more than a dense solve there.
inline constexpr std::int64_t kDenseComponentDofs = 600;

/// The beads of each connected component of h, in increasing order (components numbered as
/// connected_components numbers them).
std::vector<std::vector<std::uint32_t>> component_beads(const BlockHessian& h);

/// The block of h on one component in its own numbering (bead k of `beads`, which is sorted,
/// has dofs 3k..3k+2),
/// and its squared Frobenius norm. Throws std::invalid_argument if a bead couples outside.
struct ComponentBlock {
  std::int64_t dofs = 0;
  std::vector<MatrixEntry> entries;
  double frobenius2 = 0.0;
};
ComponentBlock component_block(const BlockHessian& h, std::span<const std::uint32_t> beads);

/// The requested part of the spectrum of h (requires an active SlepcSession): each
/// component is solved on its own and the parts are merged, e.g. the K smallest overall.
/// ModeSet::below gets the exact count of eigenvalues below each of `count_below` (pN/nm).
/// Throws SolverError.
ModeSet solve_modes(const BlockHessian& h, const SpectrumRequest& req, std::span<const double> count_below = {});

/// All 3N eigenpairs of h.
ModeSet full_modes(const BlockHessian& h, bool keep_vectors = false);

}  // namespace cytoquake::stability

#pragma once
// The Hessian of the mechanical energy, H_{i mu, j nu} = -dF_{i mu}/dx_{j nu}, by
// second-order central differences of the force field's analytic forces. Sparse: stored
// as 3x3 blocks over the pairs of beads that share an element of some force term.
//
// No symmetry is assumed while differencing: every block (i, j) comes from displacing
// bead j. The result is then symmetrised, H <- (H + H^T)/2, and the relative asymmetry
// ||H - H^T||_F / ||H||_F of the raw matrix is reported.
//
// Methods:
//  - colored (default): beads get a distance-2 colouring of the bead interaction graph
//    (Curtis-Powell-Reid: no two beads of one colour share an element or a neighbour); all
//    beads of one colour are displaced at once, and only the elements that touch them are
//    re-evaluated. Each force change is then attributable to exactly one displaced bead.
//    Cost O(N): every element is evaluated 6 times per bead it couples.
//  - naive: one coordinate at a time, with a full force evaluation for each of the 6N
//    displacements. O(N^2); the reference in tests and benchmarks.
// Both use the element set frozen at x (ForceField::update once): finite differences never
// see a neighbour pair appear or vanish.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "sim/mechanics/force_field.hpp"

namespace cytoquake::stability {

enum class HessianMethod { Colored, Naive };
std::string_view to_string(HessianMethod m);
HessianMethod hessian_method_from_string(std::string_view s);  ///< "colored" | "naive"; throws

/// Default finite-difference step, nm (see docs/stability.md for the step study).
inline constexpr double kDefaultHessianStep = 1e-4;

struct HessianOptions {
  HessianMethod method = HessianMethod::Colored;
  double step = kDefaultHessianStep;  ///< nm, > 0
};

/// Block-sparse symmetric matrix over beads: block (i, j) is the 3x3 matrix
/// H_{i mu, j nu}, row-major in (mu, nu). Rows are beads; each row lists its neighbour
/// beads in increasing order, the bead itself included.
struct BlockHessian {
  std::size_t num_beads = 0;
  std::vector<std::size_t> row_start;  ///< size num_beads + 1
  std::vector<std::uint32_t> col;      ///< neighbour bead of each block
  std::vector<double> blocks;          ///< 9 per block

  // Diagnostics of the assembly.
  double asymmetry = 0.0;  ///< ||H - H^T||_F / ||H||_F before symmetrising
  double frobenius = 0.0;  ///< ||H||_F after symmetrising, pN/nm
  /// ||(H - H^T)/2||_2 of the raw matrix, pN/nm: the antisymmetric part is pure
  /// finite-difference error (the exact Hessian is symmetric), estimated by power iteration.
  double antisymmetric_norm = 0.0;
  std::size_t colors = 0;             ///< colours used (colored method), 0 for naive
  std::size_t force_evaluations = 0;  ///< element evaluations (colored) or full evaluations (naive)
  double outside_pattern = 0.0;       ///< naive only: largest |entry| outside the block pattern (0 expected)
  double seconds = 0.0;               ///< wall time of the assembly

  std::size_t dofs() const { return 3 * num_beads; }
  std::size_t nonzeros() const { return 9 * col.size(); }
  /// Entry (r, c) in dof indices (0 if outside the pattern).
  double at(std::size_t r, std::size_t c) const;
  /// y = H v.
  void multiply(std::span<const double> v, std::span<double> y) const;
};

/// Assembles the Hessian of `ff` at x. Throws std::invalid_argument for an empty network or a
/// step that is not finite and positive.
BlockHessian assemble_hessian(sim::ForceField& ff, std::span<const double> x, const HessianOptions& opt = {});

/// Connected components of the bead interaction graph of H: component[i] for every bead,
/// numbered from 0 in order of their first bead.
std::vector<std::uint32_t> connected_components(const BlockHessian& h, std::size_t* count = nullptr);

}  // namespace cytoquake::stability

#pragma once
// Preconditioner of the minimiser from the force terms' element curvatures.
//
// M = sum over elements of ForceTerm::element_curvature (each PSD) + sigma I, a sparse
// positive-definite matrix (pN/nm) of 3 x 3 bead blocks, factorised by BlockCholesky
// (sim/minimize/block_cholesky.hpp); apply() returns z = M^-1 g. Terms without a curvature (the
// excluded volume) are left out. sigma keeps M definite where the springs leave zero modes
// (rigid motions of filaments that nothing holds). Without cross-links, the blocks that couple
// beads of two different filaments are left out: an element that couples two filaments (a
// linker or motor spring) then adds only its block diagonal by filament, which is positive
// semi-definite as the element's matrix is, and M is block-diagonal by filament: each
// filament sees the springs on it as anchored to fixed points, and the factorisation has
// no fill between filaments. The element lists must not change
// between construction and the last refresh: one preconditioner serves one minimisation of
// one ForceField, and every refresh reuses the symbolic factorisation.
#include <cstdint>
#include <memory>
#include <span>

namespace cytoquake::sim {

class BlockCholesky;
class ForceField;

class CurvaturePreconditioner {
 public:
  /// sigma of M, pN/nm: below the softest stiffness that matters here (collective modes of
  /// the cross-linked network, ~0.1-1 pN/nm); 0.005 slowed C33 minimisations, 0.05 and 0.5
  /// gave the same counts (docs/performance.md).
  static constexpr double kShift = 0.05;

  /// Builds M at x. refresh_every: CG iterations between rebuilds at the current point (>= 1);
  /// cross_links: keep the couplings between filaments (above). factor: a factorisation kept by
  /// the caller between preconditioners (one simulation cycle to the next), used instead of an
  /// own one; its ordering and symbolic factorisation serve again while the block pattern is
  /// the same (BlockCholesky::analyze), which changes no number. It must outlive this object.
  CurvaturePreconditioner(const ForceField& ff, std::span<const double> x, std::int64_t refresh_every,
                          bool cross_links = true, BlockCholesky* factor = nullptr);
  ~CurvaturePreconditioner();
  CurvaturePreconditioner(CurvaturePreconditioner&&) noexcept;
  CurvaturePreconditioner& operator=(CurvaturePreconditioner&&) noexcept;

  /// z = M^-1 g.
  void apply(std::span<const double> g, std::span<double> z) const;
  /// Rebuilds M at x when `iteration` is a multiple of refresh_every; true if it did.
  bool refresh(std::span<const double> x, std::int64_t iteration);
  /// Number of factorisations so far.
  std::int64_t builds() const { return builds_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::int64_t refresh_every_;
  std::int64_t builds_ = 0;
};

}  // namespace cytoquake::sim

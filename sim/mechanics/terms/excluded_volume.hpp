#pragma once
// Cylinder-cylinder excluded volume, one element per interacting cylinder pair:
//   U_ij = K_vol int_0^1 int_0^1 ds dt / |r_i(s) - r_j(t)|^4,
// r_i(s) = r_i + s (r_{i+1} - r_i). K_vol in pN nm^5 (s, t are dimensionless).
//
// Elements: the cylinder pairs whose segments come closer than the cut-off (minimum
// segment-segment distance; CylinderNeighborList keeps them from one configuration to the
// next). The integrand is at most d_min^-4, so a pair beyond the cut-off d_c carries at most
// K_vol / d_c^4 (1e-3 pN nm = 2.4e-4 kT at the defaults): that is the energy neglected per
// pair. The energy is a function of the positions alone: update(x) makes the elements the
// pairs within the cut-off at x. Evaluating an element never re-tests the cut-off, so finite
// differences see a fixed, smooth set of pairs.
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/core/network.hpp"
#include "sim/core/vec3.hpp"
#include "sim/mechanics/cylinder_neighbor_list.hpp"
#include "sim/mechanics/force_term.hpp"
#include "sim/mechanics/terms/cylinder_pair_integral.hpp"

namespace cytoquake::sim {

class ExcludedVolume final : public ElementwiseTerm<ExcludedVolume> {
 public:
  ExcludedVolume(const Network& net, const MechanicsParams& p);

  std::string_view name() const override { return "excluded_volume"; }
  void update(std::span<const double> x) override;
  std::size_t num_elements() const override { return k_ == 0.0 ? 0 : pairs_.active().size(); }
  ElementBeads element_beads(std::size_t e) const override {
    const auto [i, j] = pairs_.active()[e];
    const std::uint32_t bi = pairs_.cylinder(i).b0, bj = pairs_.cylinder(j).b0;
    return {{bi, bi + 1, bj, bj + 1}, 4};
  }
  std::string describe_element(std::size_t e) const override;

  /// Takes over other's neighbour list (CylinderNeighborList::adopt) when both terms have the
  /// same parameters; returns true if it did. The elements at any x are the same either way.
  bool adopt_neighbors(const ExcludedVolume& other) { return other.k_ == k_ && pairs_.adopt(other.pairs_); }
  const CylinderNeighborList& neighbor_list() const { return pairs_; }

  template <bool kForces>
  double eval(std::span<const double> x, std::size_t e, std::span<double> f) const {
    const auto [ci, cj] = pairs_.active()[e];
    const std::uint32_t bi = pairs_.cylinder(ci).b0, bj = pairs_.cylinder(cj).b0;
    const Vec3 ri = bead(x, bi), rj = bead(x, bj);
    const Vec3 a = bead(x, bi + 1) - ri, b = bead(x, bj + 1) - rj, P = ri - rj;
    const CylinderPairIntegral q = cylinder_pair_integral(P, a, b, kForces);
    if constexpr (kForces) {
      if (std::isfinite(q.I)) {
        const Vec3 ga = k_ * q.da, gb = k_ * q.db, gp = k_ * q.dP;  // dU/da, dU/db, dU/dP
        add_to_bead(f, bi, ga - gp);
        add_to_bead(f, bi + 1, -ga);
        add_to_bead(f, bj, gb + gp);
        add_to_bead(f, bj + 1, -gb);
      }
    }
    return k_ * q.I;
  }

 private:
  double k_;
  CylinderNeighborList pairs_;
};

}  // namespace cytoquake::sim

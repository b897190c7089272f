#pragma once
// Cylinder-cylinder excluded volume, one element per interacting cylinder pair:
//   U_ij = K_vol int_0^1 int_0^1 ds dt / |r_i(s) - r_j(t)|^4,
// r_i(s) = r_i + s (r_{i+1} - r_i). K_vol in pN nm^5 (s, t are dimensionless).
//
// Pairs: every two cylinders that are neither the same nor adjacent in one filament and
// whose segments come closer than the cut-off (minimum segment-segment distance). The
// integrand is at most d_min^-4, so a pair beyond the cut-off d_c carries at most
// K_vol / d_c^4 (1e-3 pN nm = 2.4e-4 kT at the defaults): that is the energy neglected per
// pair. The energy is a function of the positions alone: update(x) rebuilds a Verlet
// candidate list (cell list, cut-off plus a skin) when some bead has moved more than half
// the skin since the last build, then keeps the candidates within the cut-off at x.
// Elements are the pairs interacting at the last update(); evaluating an element never
// re-tests the cut-off, so finite differences see a fixed, smooth set of pairs.
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/force_term.hpp"
#include "sim/network.hpp"
#include "sim/terms/cylinder_pair_integral.hpp"
#include "sim/vec3.hpp"

namespace cytoquake::sim {

class ExcludedVolume final : public ElementwiseTerm<ExcludedVolume> {
 public:
  /// Extra range of the candidate list beyond the cut-off, nm.
  static constexpr double kSkin = 10.0;
  /// Relative safety margin (of the cut-off) on the distance bound that lets update() skip
  /// the distance test of a candidate; far above the rounding of a segment distance.
  static constexpr double kDistanceMargin = 1e-9;

  ExcludedVolume(const Network& net, const MechanicsParams& p);

  std::string_view name() const override { return "excluded_volume"; }
  void update(std::span<const double> x) override;
  std::size_t num_elements() const override { return active_.size(); }
  ElementBeads element_beads(std::size_t e) const override {
    const auto [i, j] = active_[e];
    return {{cyl_[i].b0, cyl_[i].b0 + 1, cyl_[j].b0, cyl_[j].b0 + 1}, 4};
  }
  std::string describe_element(std::size_t e) const override;

  /// Takes over other's candidate list when both terms describe the same cylinders with the
  /// same parameters (e.g. the force fields of consecutive simulation cycles without a
  /// cylinder added or removed) and returns true. The pairs at any x are the same either way:
  /// update() tests the list's build point against its skin as always.
  bool adopt_candidates(const ExcludedVolume& other);

  /// Candidate pairs currently held (diagnostic), and how many times the list was rebuilt.
  std::size_t num_candidates() const { return candidates_.size(); }
  std::size_t num_rebuilds() const { return rebuilds_; }

  template <bool kForces>
  double eval(std::span<const double> x, std::size_t e, std::span<double> f) const {
    const auto [ci, cj] = active_[e];
    const std::uint32_t bi = cyl_[ci].b0, bj = cyl_[cj].b0;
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
  struct Cyl {
    std::uint32_t b0;
    std::uint32_t filament, cylinder;
    bool operator==(const Cyl&) const = default;
  };
  void rebuild(std::span<const double> x);

  double k_, cutoff_;
  std::vector<Cyl> cyl_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> candidates_;  ///< sorted (i < j)
  std::vector<double> build_distance_;  ///< segment distance of each candidate at the build, nm
  std::vector<std::pair<std::uint32_t, std::uint32_t>> active_;
  std::vector<double> x_at_build_;
  std::size_t rebuilds_ = 0;
};

}  // namespace cytoquake::sim

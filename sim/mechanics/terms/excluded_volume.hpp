#pragma once
// Cylinder-cylinder excluded volume, one element per interacting cylinder pair:
//   U_ij = K_vol int_0^1 int_0^1 ds dt / |r_i(s) - r_j(t)|^4,
// r_i(s) = r_i + s (r_{i+1} - r_i). K_vol in pN nm^5 (s, t are dimensionless).
//
// Pairs: every two cylinders that are neither the same nor adjacent in one filament and
// whose segments come closer than the cut-off (minimum segment-segment distance). The
// integrand is at most d_min^-4, so a pair beyond the cut-off d_c carries at most
// K_vol / d_c^4 (1e-3 pN nm = 2.4e-4 kT at the defaults): that is the energy neglected per
// pair. The energy is a function of the positions alone: update(x) keeps a Verlet candidate
// list (cut-off plus a skin) in which every bead has a build point; a bead that has moved more
// than half the skin from it gets a new one and its cylinders a new search against the
// others' build points (a cell list rebuilds everything when that concerns many cylinders);
// then the candidates within the cut-off at x are kept, in sorted order.
// Elements are the pairs interacting at the last update(); evaluating an element never
// re-tests the cut-off, so finite differences see a fixed, smooth set of pairs.
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/mechanics/force_term.hpp"
#include "sim/core/network.hpp"
#include "sim/mechanics/terms/cylinder_pair_integral.hpp"
#include "sim/core/vec3.hpp"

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

  /// Takes over other's candidate list (e.g. the previous simulation cycle's), matching
  /// cylinders by the ids of their two beads, when both terms have the same parameters and
  /// other has a list; returns true if it did. Pairs of cylinders that other did not have are
  /// searched at the next update(), against the beads' build points. The pairs at any x, and
  /// their order, are the same either way: update() tests every bead's move since its build
  /// point against the skin as always, and the list is kept sorted.
  bool adopt_candidates(const ExcludedVolume& other);

  /// Candidate pairs currently held (diagnostic), and how many times the list was rebuilt.
  std::size_t num_candidates() const { return candidates_.size(); }
  std::size_t num_rebuilds() const { return rebuilds_; }
  /// Cylinders searched afresh without a whole rebuild (moved beads, adoptions), in total.
  std::size_t num_fresh_searches() const { return fresh_searches_; }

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
  /// Sorts (pair, build distance) entries into candidates_ and build_distance_.
  void set_candidates(std::vector<std::pair<std::pair<std::uint32_t, std::uint32_t>, double>>& found);
  /// Neither the same cylinder nor adjacent ones of one filament.
  bool pair_allowed(std::uint32_t i, std::uint32_t j) const {
    return !(cyl_[i].filament == cyl_[j].filament &&
             (cyl_[i].cylinder == cyl_[j].cylinder + 1 || cyl_[j].cylinder == cyl_[i].cylinder + 1 || i == j));
  }
  /// New build points (x) for fresh_beads_, and new candidates for the cylinders in fresh_
  /// (adopted without candidates, or holding a bead that moved beyond half the skin).
  void add_fresh(std::span<const double> x);

  double k_, cutoff_;
  std::vector<Cyl> cyl_;
  static constexpr std::uint32_t kNoCylinder = 0xffffffffu;
  /// More than 1/kPartialFraction of the cylinders to search afresh: a whole rebuild instead.
  static constexpr std::size_t kPartialFraction = 8;
  std::vector<std::uint64_t> bead_ids_;        ///< network bead id of each bead index
  std::vector<std::uint32_t> cyl_from_bead_;  ///< the cylinder starting at each bead, or kNoCylinder
  std::vector<std::uint32_t> fresh_;          ///< cylinders to search afresh, ascending
  std::vector<std::uint32_t> fresh_beads_;    ///< beads whose build point is to be set
  bool add_fresh_pending_ = false;             ///< an adoption left fresh_ for the next update()
  std::vector<double> bead_move_, cyl_move_;   ///< update() scratch: moves from the build points, nm
  std::vector<std::pair<std::uint32_t, std::uint32_t>> candidates_;  ///< sorted (i < j)
  std::vector<double> build_distance_;  ///< segment distance of each candidate at the build, nm
  std::vector<std::pair<std::uint32_t, std::uint32_t>> active_;
  std::vector<double> x_at_build_;
  std::size_t rebuilds_ = 0;
  std::size_t fresh_searches_ = 0;
};

}  // namespace cytoquake::sim

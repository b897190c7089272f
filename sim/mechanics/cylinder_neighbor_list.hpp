#pragma once
// The cylinder pairs of a network whose segments come closer than a cut-off, kept as a
// Verlet list (cut-off plus a skin) from one configuration to the next: the element set of
// the excluded-volume term.
//
// Pairs: every two cylinders that are neither the same nor adjacent in one filament. Every
// bead has a build point; update(x) gives a bead that has moved more than half the skin
// from it a new one and its cylinders a new search against the others' build points (a cell
// list rebuilds everything when that concerns many cylinders); then the candidates whose
// segment distance at x is below the cut-off are the active pairs, in sorted order. The
// active set at any x, and its order, do not depend on when or how the candidates were
// built (a canonical order: the summation order of the energy follows it).
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "sim/core/network.hpp"

namespace cytoquake::sim {

class CylinderNeighborList {
 public:
  using Pair = std::pair<std::uint32_t, std::uint32_t>;  ///< cylinder indices, first < second
  struct Cylinder {
    std::uint32_t b0;  ///< first bead; the second is b0 + 1
    std::uint32_t filament, cylinder;
    bool operator==(const Cylinder&) const = default;
  };

  /// Extra range of the candidate list beyond the cut-off, nm.
  static constexpr double kSkin = 10.0;
  /// Relative safety margin (of the cut-off) on the distance bound that lets update() skip
  /// the distance test of a candidate; far above the rounding of a segment distance.
  static constexpr double kDistanceMargin = 1e-9;
  /// From this many cylinders to search afresh on (beads moved beyond half the skin), their
  /// partners come from a cell list instead of a scan of every cylinder (the same pairs).
  static constexpr std::size_t kFreshCellListFrom = 8;

  /// The cylinders of net (filament order); cutoff in nm. No pairs until update().
  CylinderNeighborList(const Network& net, double cutoff);

  /// The active pairs at x (none where a coordinate is not finite).
  void update(std::span<const double> x);
  std::span<const Pair> active() const { return active_; }
  const Cylinder& cylinder(std::uint32_t c) const { return cyl_[c]; }

  /// Takes over other's candidates (the list of the same network one simulation cycle
  /// earlier), matching cylinders by the ids of their two beads, when both have the same
  /// cut-off and other has a list; returns true if it did. Pairs of cylinders that other did
  /// not have are searched at the next update(), against the beads' build points. The active
  /// pairs at any x are the same either way.
  bool adopt(const CylinderNeighborList& other);

  /// Candidate pairs currently held (diagnostic), and how many times the list was rebuilt.
  std::size_t num_candidates() const { return candidates_.size(); }
  std::size_t num_rebuilds() const { return rebuilds_; }
  /// Cylinders searched afresh without a whole rebuild (moved beads, adoptions), in total.
  std::size_t num_fresh_searches() const { return fresh_searches_; }

 private:
  using Found = std::vector<std::pair<Pair, double>>;  ///< pairs with their segment distance, nm
  void rebuild(std::span<const double> x);
  /// Sorts found into candidates_ and build_distance_.
  void set_candidates(Found& found);
  /// Neither the same cylinder nor adjacent ones of one filament.
  bool pair_allowed(std::uint32_t i, std::uint32_t j) const {
    return !(cyl_[i].filament == cyl_[j].filament &&
             (cyl_[i].cylinder == cyl_[j].cylinder + 1 || cyl_[j].cylinder == cyl_[i].cylinder + 1 || i == j));
  }
  /// New build points (x) for fresh_beads_, and new candidates for the cylinders in fresh_
  /// (adopted without candidates, or holding a bead that moved beyond half the skin).
  void add_fresh(std::span<const double> x);

  static constexpr std::uint32_t kNoCylinder = 0xffffffffu;
  /// More than 1/kPartialFraction of the cylinders to search afresh: a whole rebuild instead.
  static constexpr std::size_t kPartialFraction = 8;

  double cutoff_;
  std::vector<Cylinder> cyl_;
  std::vector<std::uint64_t> bead_ids_;        ///< network bead id of each bead index
  std::vector<std::uint32_t> cyl_from_bead_;  ///< the cylinder starting at each bead, or kNoCylinder
  std::vector<double> updated_at_;            ///< x of the last update()
  std::vector<std::uint32_t> fresh_;          ///< cylinders to search afresh, ascending
  std::vector<std::uint32_t> fresh_beads_;    ///< beads whose build point is to be set
  bool add_fresh_pending_ = false;             ///< an adoption left fresh_ for the next update()
  std::vector<double> bead_move_, cyl_move_;   ///< update() scratch: moves from the build points, nm
  std::vector<Pair> candidates_;               ///< sorted
  std::vector<double> build_distance_;         ///< segment distance of each candidate at the build, nm
  std::vector<Pair> active_;
  std::vector<double> x_at_build_;
  std::size_t rebuilds_ = 0;
  std::size_t fresh_searches_ = 0;
};

}  // namespace cytoquake::sim

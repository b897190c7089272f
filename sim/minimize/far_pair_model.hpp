#pragma once
// The energy of a force field with its distant excluded-volume pairs linearised, as a
// minimiser objective (value = energy, pN nm; gradient = -forces, pN).
//
// Why: in a minimisation after one chemistry step the beads move by a few nanometres at
// most, while most excluded-volume pairs within the cut-off are 20-50 nm apart, where a
// pair's force changes by ~1e-3 pN per nm (docs/model.md, Minimiser); their exact integrals
// are most of the cost of an evaluation. This model keeps every other term and the pairs
// closer than `far_distance` exact, and replaces each other pair p by its first-order Taylor
// expansion about the point y_p where it was last evaluated:
//
//   U~(x) = N(x) + sum_p [ U_p(y_p) + g_p(y_p) . (x - y_p) ],
//
// N the exact energy of the other terms and of the near pairs (a fixed pair set, no cut-off
// re-test: a smooth function), g_p the pair's gradient. Built at x0, every y_p = x0 and the
// model equals the exact energy and gradient there. A far pair at segment distance d_p at y_p
// may come no closer than `min_distance` under the model: trial points where the beads of its
// two cylinders have moved farther than d_p - min_distance together since y_p are rejected
// (+inf; a segment distance changes by at most that sum). relinearize(x) evaluates the pairs
// that have used much of that room exactly again at x (those now closer than far_distance
// join the exact set). sim::minimize alternates minimisations of this model with
// re-linearisations, and accepts a point only on an exact evaluation (force_field.cpp).
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/mechanics/pair_memo.hpp"

namespace cytoquake::sim {

class ForceField;
class ExcludedVolume;

class FarPairModel {
 public:
  /// Evaluates ff exactly at x0, pair by pair (energy0(), forces0()); a non-finite energy
  /// throws ForceField's NonFiniteEnergy naming the element. Requires 0 <= min_distance <
  /// far_distance (nm). Pairs found in the memo are not evaluated again (the results are the
  /// same numbers either way).
  FarPairModel(ForceField& ff, std::span<const double> x0, double far_distance, double min_distance,
               const PairMemo* memo = nullptr);

  /// Replaces memo's contents by the pair results of the exact evaluation at x0, moved
  /// there (no copy): a model not yet built (first used) can then no longer be built, and
  /// using it throws std::logic_error; energy0, forces0 and term_energies0 stay.
  void store(PairMemo& memo);

  /// The exact energy (pN nm) and forces (pN) at x0, and the energy of each term of ff there.
  double energy0() const { return energy0_; }
  std::span<const double> forces0() const { return forces0_; }
  std::span<const double> term_energies0() const { return term_energies0_; }

  /// U~(x), grad = dU~/dx; +inf where room_exceeded(x, 1) or N is not finite (the line
  /// search then backs off).
  double operator()(std::span<const double> x, std::span<double> grad) const;

  /// Largest fraction of its room d_p - min_distance that any far pair has used at x: the
  /// largest bead displacements of its two cylinders since y_p, summed, over the room.
  double margin_used(std::span<const double> x) const;
  /// margin_used(x) > fraction, decided without the maximum: false at once when no bead has
  /// moved far enough from x0 for any pair to reach it, else true at the first pair that
  /// does (the minimiser asks this at every evaluation and accepted step).
  bool room_exceeded(std::span<const double> x, double fraction) const;

  /// Re-linearises at x every far pair that has used more than `fraction` of its room;
  /// returns how many. With `value` and `grad` holding U~ and its gradient at x before, they
  /// hold the re-linearised model's after (to rounding: each pair's change is added).
  std::size_t relinearize(std::span<const double> x, double fraction, double* value = nullptr,
                          std::span<double> grad = {});

  std::size_t num_near_pairs() const {
    build_model();
    return near_.size();
  }
  std::size_t num_far_pairs() const {
    build_model();
    return far_.size();
  }

 private:
  struct FarPair {
    std::size_t element;
    std::array<std::uint32_t, 4> beads;  ///< cylinder i's two beads, then cylinder j's
    std::array<double, 12> y;            ///< bead coordinates at the linearisation, nm
    std::array<double, 12> g;            ///< gradient there, pN
    std::array<double, 4> offset;        ///< |y - x0| of each bead, nm
    double c;                            ///< U_p(y_p) + g_p . (x0 - y_p), pN nm
    double inv_room;                     ///< 1 / (d_p - min_distance), 1/nm
  };
  double exact_part(std::span<const double> x, std::span<double> f) const;  // N(x), f -= dN/dx
  // Sets p's element, beads and y to pair e at x.
  void locate(std::span<const double> x, std::size_t e, FarPair& p) const;
  // Evaluates element e (these beads) exactly at x: g, the gradient; returns the energy.
  double evaluate(std::span<const double> x, std::size_t e, const std::array<std::uint32_t, 4>& beads,
                  std::array<double, 12>& g);
  static double pair_distance(const PairMemo::Coords& y);  // segment distance at y, nm
  // With p's energy u and segment distance d at y: c, offsets, room.
  void finish(FarPair& p, double u, double d) const;
  double pair_use(std::span<const double> x, const FarPair& p) const;
  // What the room test reads of each far pair, parallel to far_ (compact: the test runs at
  // every evaluation over every far pair).
  // (A pair's beads are {a, a + 1, b, b + 1}: cylinder a's, then cylinder b's.)
  struct Room {
    std::uint32_t a, b;    ///< first bead of each cylinder
    double off_a, off_b;   ///< largest offset of each cylinder's beads, nm
    double inv_room;
  };
  static Room room_of(const FarPair& p) {
    return {p.beads[0], p.beads[2], std::max(p.offset[0], p.offset[1]), std::max(p.offset[2], p.offset[3]),
            p.inv_room};
  }
  // An upper bound on pair_use from the cylinders' largest bead displacements from x0 in
  // moved_ (|x - y| <= |x - x0| + |x0 - y|): tight for the pairs still linearised at x0, two
  // lookups for all.
  double pair_use_bound(const Room& r) const {
    return (moved_[r.a] + r.off_a + moved_[r.b] + r.off_b) * r.inv_room;
  }
  void note_room(const Room& r) const {
    max_offsets_ = std::max(max_offsets_, r.off_a + r.off_b);
    max_inv_room_ = std::max(max_inv_room_, r.inv_room);
  }
  // moved_[b] = max(|x - x0|) over beads b and b + 1 (the cylinder starting at b); returns
  // the largest.
  double measure_moves(std::span<const double> x) const;
  void add_far(const FarPair& p, double sign) const;  // g_far_, c_far_ += sign * p's share
  // Sorts the pairs of the exact evaluation into near and far and linearises the far ones at
  // x0, once, on the first use of the model.
  void build_model() const;
  // Lists the far pairs by cylinder (after build_model and every re-linearisation), for
  // room_exceeded: a pair's bound stays within a fraction f of its room while both of its
  // cylinders have moved at most (f room - its offsets) / 2, so only the pairs of cylinders
  // that moved more than that for their least roomy pair need a look.
  void index_rooms() const;
  // The smallest room and largest offsets of the pairs of cylinder c again (after a
  // re-linearisation that kept every pair far and in its place: the lists stay as they are).
  void index_cylinder(std::uint32_t c) const;
  // Below this the bound of every pair of the cylinder starting at bead c is at most f (a lower
  // bound of (f room - offsets) / 2 over its pairs; the factor covers the rounding of the
  // bound's own sums).
  double cold_below(std::size_t c, double f) const {
    constexpr double kMargin = 1.0 - 1e-9;
    return 0.5 * (f * cyl_room_min_[c] * kMargin - cyl_offsets_max_[c]);
  }

  const ForceField* ff_;
  const ExcludedVolume* ev_ = nullptr;  // the concrete type: its element calls are not virtual
  double far_distance_, min_distance_;
  // The model, built from built_ on first use (build_model; mutable for that alone).
  mutable bool modelled_ = false;
  bool stored_ = false;  ///< built_ was moved out by store()
  mutable std::vector<std::size_t> near_;  ///< excluded-volume elements kept exact
  mutable std::vector<FarPair> far_;
  mutable std::vector<Room> rooms_;  ///< room_of(far_[k])
  // Over rooms_: the largest off_a + off_b and the largest inv_room (upper bounds: they may
  // stay above the true maxima after a re-linearisation), for room_exceeded's first test.
  mutable double max_offsets_ = 0.0, max_inv_room_ = 0.0;
  mutable std::vector<double> g_far_;  ///< sum of the far pairs' g_p, pN
  mutable double c_far_ = 0.0;         ///< sum of their c_p, pN nm: far part = c_far_ + g_far_ . (x - x0)
  std::vector<double> x0_;
  double energy0_ = 0.0;
  std::vector<double> forces0_;
  std::vector<double> term_energies0_;
  std::vector<double> scratch_;  ///< zero outside element evaluations
  std::vector<PairMemo::Entry> built_;  ///< every pair's exact result at x0, in element order
  std::vector<std::array<std::uint32_t, 4>> built_beads_;  ///< and its beads
  mutable std::vector<double> moved_;  ///< cylinder displacements from x0 (scratch), nm
  // index_rooms: by the first bead c of a cylinder, its far pairs (indices into rooms_) at
  // cyl_pairs_[cyl_start_[c] .. cyl_start_[c + 1]), the smallest room of those pairs (nm) and
  // their largest off_a + off_b (nm).
  mutable std::vector<std::uint32_t> cyl_start_, cyl_pairs_;
  mutable std::vector<double> cyl_room_min_, cyl_offsets_max_;
  std::vector<std::uint32_t> touched_;  ///< relinearize: the cylinders of its re-linearised pairs
};

}  // namespace cytoquake::sim

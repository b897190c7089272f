// The excluded-volume neighbour list: the pairs within the cut-off at any x are exactly the
// brute-force pairs, whatever the history of rebuilds, partial searches and adoptions
// (through the term that uses them: energies bit for bit against a fresh term).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <span>
#include <string>

#include "sim/core/segment_distance.hpp"
#include "sim/mechanics/cylinder_neighbor_list.hpp"
#include "sim/mechanics/terms/excluded_volume.hpp"
#include "support/networks.hpp"

using namespace cytoquake::sim;
using cqtest::random_two_cylinder_filaments;

namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

// The term's pairs, by their cylinders' first beads.
PairSet active_pairs(const ExcludedVolume& ev) {
  PairSet got;
  for (std::size_t e = 0; e < ev.num_elements(); ++e) {
    const ElementBeads b = ev.element_beads(e);
    got.insert({b.index[0], b.index[2]});
  }
  return got;
}

// Every pair of cylinders of a random_two_cylinder_filaments network (cylinder k of filament f
// starts at bead 3 f + k) closer than the cut-off at x; `near_cutoff` counts the pairs within
// a skin of it.
PairSet brute_force_pairs(std::span<const double> x, double cutoff, std::size_t* near_cutoff = nullptr) {
  PairSet want;
  const std::size_t nb = x.size() / 3;
  for (std::uint32_t i = 0; i + 1 < nb; ++i)
    for (std::uint32_t j = i + 1; j + 1 < nb; ++j) {
      if (i % 3 == 2 || j % 3 == 2 || j == i + 1) continue;  // last bead of a filament; adjacent
      const Vec3 ri = bead(x, i), rj = bead(x, j);
      const double d = segment_distance(ri, bead(x, i + 1) - ri, rj, bead(x, j + 1) - rj);
      if (near_cutoff != nullptr && std::abs(d - cutoff) < CylinderNeighborList::kSkin) ++*near_cutoff;
      if (d < cutoff) want.insert({i, j});
    }
  return want;
}

}  // namespace

TEST(CylinderNeighborList, NeighborListGivesAFunctionOfPositionsAlone) {
  // Energy after a random walk of the beads (with list rebuilds along the way) equals the
  // energy of a fresh term built at the final positions, bit for bit.
  MechanicsParams p;
  std::mt19937_64 rng(5);
  const Network net = random_two_cylinder_filaments(30, 600.0, rng);
  ExcludedVolume walker(net, p);
  auto x = net.positions();
  std::normal_distribution<double> step(0.0, 1.5);
  for (int it = 0; it < 40; ++it) {
    for (double& v : x) v += step(rng);
    walker.update(x);
  }
  EXPECT_GT(walker.neighbor_list().num_rebuilds(), 1u);
  ExcludedVolume fresh(net, p);
  fresh.update(x);
  ASSERT_EQ(walker.num_elements(), fresh.num_elements());
  EXPECT_EQ(walker.energy(x), fresh.energy(x));
}

TEST(CylinderNeighborList, PairSetEqualsBruteForceAlongAWalk) {
  // update() skips the distance test of candidates whose distance at the last build keeps
  // them clear of the cut-off; the pair set must still be exactly the brute-force one.
  // Small steps (many updates between rebuilds) with filaments placed so that many pairs
  // sit near the cut-off, three filaments drifting 1 nm per step and three plus-end beads
  // alone (their cylinders are searched afresh again and again while the others keep their
  // build points).
  MechanicsParams p;
  std::mt19937_64 rng(11);
  const Network net = random_two_cylinder_filaments(40, 400.0, rng);
  ExcludedVolume ev(net, p);
  auto x = net.positions();
  std::normal_distribution<double> step(0.0, 0.4);
  std::size_t near_cutoff = 0;
  for (int it = 0; it < 60; ++it) {
    for (double& v : x) v += step(rng);
    for (std::size_t b = 0; b < 9; ++b) x[3 * b] += 1.0;  // three filaments drift through the others
    for (std::size_t b : {11, 14, 17}) x[3 * b + 1] += 1.0;  // and three plus ends alone
    ev.update(x);
    if (it % 2 == 0) ev.update(x);  // the same x again (as the end loads after the last exact evaluation)
    ASSERT_EQ(active_pairs(ev), brute_force_pairs(x, p.excluded_volume_cutoff, &near_cutoff)) << "step " << it;
  }
  EXPECT_GT(ev.neighbor_list().num_fresh_searches(), 10u);  // beads beyond half the skin: their cylinders searched afresh
  EXPECT_GT(near_cutoff, 100u);
}

TEST(CylinderNeighborList, ManyFreshCylindersFoundThroughCellsAsByTheFullScan) {
  // Between kFreshCellListFrom and 1/kPartialFraction of the cylinders searched afresh per
  // update (the partners come from a cell list): the pair set is still the brute-force one.
  MechanicsParams p;
  std::mt19937_64 rng(23);
  const Network net = random_two_cylinder_filaments(200, 500.0, rng);
  ExcludedVolume ev(net, p);
  auto x = net.positions();
  const std::size_t nb = x.size() / 3;
  std::uniform_int_distribution<std::size_t> pick(0, nb - 1);
  std::normal_distribution<double> jump(0.0, 6.0);
  ev.update(x);
  const std::size_t rebuilds = ev.neighbor_list().num_rebuilds();
  for (int it = 0; it < 12; ++it) {
    for (int k = 0; k < 12; ++k) {  // 12 beads jump ~10 nm: their 12-24 cylinders go fresh
      const std::size_t b = pick(rng);
      for (int c = 0; c < 3; ++c) x[3 * b + c] += jump(rng);
    }
    ev.update(x);
    ASSERT_EQ(active_pairs(ev), brute_force_pairs(x, p.excluded_volume_cutoff)) << "step " << it;
  }
  EXPECT_EQ(ev.neighbor_list().num_rebuilds(), rebuilds);  // partial searches only
  EXPECT_GT(ev.neighbor_list().num_fresh_searches(), 12u * CylinderNeighborList::kFreshCellListFrom);
}

TEST(CylinderNeighborList, AdoptedCandidatesSurviveAddedAndRemovedCylinders) {
  // The previous cycle's list, taken over after cylinders were added (a new plus-end bead, a
  // new minus-end bead), removed (a plus-end cylinder, a whole filament) and beads moved,
  // gives exactly the pairs and energy of a fresh term, bit for bit, along a walk.
  MechanicsParams p;
  std::mt19937_64 rng(23);
  Network net = random_two_cylinder_filaments(40, 400.0, rng);
  net.assign_bead_ids();
  ExcludedVolume before(net, p);
  before.update(net.positions());
  Network next = net;
  auto grow_plus = [&](Filament& f) {
    const Vec3 d = f.beads.back() - f.beads[f.beads.size() - 2];
    f.beads.push_back(f.beads.back() + d);
    f.cylinder_monomers.push_back(20);
    f.bead_ids.push_back(next.next_bead_id++);
  };
  grow_plus(next.filaments[3]);
  {
    Filament& f = next.filaments[5];  // minus end
    const Vec3 d = f.beads[0] - f.beads[1];
    f.beads.insert(f.beads.begin(), f.beads[0] + d);
    f.cylinder_monomers.insert(f.cylinder_monomers.begin(), 20);
    f.bead_ids.insert(f.bead_ids.begin(), next.next_bead_id++);
  }
  for (Filament* f : {&next.filaments[7], &next.filaments[20]}) {
    f->beads.pop_back();
    f->cylinder_monomers.pop_back();
    f->bead_ids.pop_back();
  }
  next.filaments.erase(next.filaments.begin() + 10);
  auto x = next.positions();
  ExcludedVolume adopted(next, p);
  ASSERT_TRUE(adopted.adopt_neighbors(before));
  std::normal_distribution<double> step(0.0, 0.2);
  // beads of the two new cylinders (the filament erased lies after both)
  const auto off = next.bead_offsets();
  const std::set<std::uint32_t> fresh_beads{static_cast<std::uint32_t>(off[3] + 3), static_cast<std::uint32_t>(off[5])};
  std::size_t fresh_pairs = 0;
  for (int it = 0; it < 30; ++it) {
    if (it > 0)
      for (double& v : x) v += step(rng);
    adopted.update(x);
    ExcludedVolume fresh(next, p);
    fresh.update(x);
    ASSERT_EQ(adopted.num_elements(), fresh.num_elements()) << "step " << it;
    for (std::size_t e = 0; e < fresh.num_elements(); ++e) {
      ASSERT_EQ(adopted.element_beads(e).index, fresh.element_beads(e).index) << "step " << it << ", element " << e;
      const ElementBeads eb = fresh.element_beads(e);
      for (auto b : eb.beads()) fresh_pairs += fresh_beads.count(b);
    }
    ASSERT_EQ(adopted.energy(x), fresh.energy(x)) << "step " << it;
  }
  EXPECT_EQ(adopted.neighbor_list().num_rebuilds(), 0u);  // no rebuild hid an error of the adoption
  EXPECT_GT(adopted.num_elements(), 20u);
  EXPECT_GT(fresh_pairs, 0u);  // the new cylinders' own pairs were searched and found
  // A term with other parameters is not taken over.
  MechanicsParams q = p;
  q.excluded_volume_cutoff *= 1.5;
  ExcludedVolume other(next, q);
  EXPECT_FALSE(other.adopt_neighbors(before));
}


// The excluded-volume term's elements: the pairs within the cut-off, neither the same nor
// adjacent cylinders of one filament. (The integral: test_cylinder_pair_integral.cpp; how
// the pairs are kept: tests/sim/mechanics/test_cylinder_neighbor_list.cpp.)
#include <gtest/gtest.h>

#include <set>
#include <vector>
#include <string>

#include "sim/mechanics/terms/excluded_volume.hpp"
#include "support/numerics.hpp"

using namespace cytoquake::sim;

TEST(ExcludedVolume, PairSelection) {
  MechanicsParams p;
  p.excluded_volume_cutoff = 30.0;
  Network net;
  net.box = {1000, 1000, 1000};
  // A bent filament whose cylinders 0 and 3 come within 10 nm of each other, and a second
  // filament 20 nm away from cylinders 0 and 1 (it starts 20 nm beyond their shared bead)
  // and at least 54 nm from cylinders 2 and 3.
  net.filaments.push_back(
      {{{300, 300, 300}, {354, 300, 300}, {354, 354, 300}, {300, 354, 300}, {300, 310, 300}}, {20, 20, 20, 16}, {}});
  net.filaments.push_back({{{374, 300, 300}, {374, 250, 300}}, {19}, {}});
  ExcludedVolume ev(net, p);
  const auto x = net.positions();
  ev.update(x);
  std::set<std::string> pairs;
  for (std::size_t e = 0; e < ev.num_elements(); ++e) pairs.insert(ev.describe_element(e));
  // Same-filament pairs (0,2) and (1,3) are 54 nm apart: beyond 30 nm. (0,3): 10 nm.
  EXPECT_TRUE(pairs.count("filament 0 cylinder 0 with filament 0 cylinder 3")) << ev.num_elements();
  EXPECT_TRUE(pairs.count("filament 0 cylinder 1 with filament 1 cylinder 0"));
  EXPECT_TRUE(pairs.count("filament 0 cylinder 0 with filament 1 cylinder 0"));
  EXPECT_FALSE(pairs.count("filament 0 cylinder 0 with filament 0 cylinder 1"));  // adjacent
  EXPECT_FALSE(pairs.count("filament 0 cylinder 0 with filament 0 cylinder 2"));  // 54 nm
  EXPECT_EQ(pairs.size(), 3u);
}

TEST(ExcludedVolume, ForcesAreTheGradient) {
  // The forces (from the integral's moments, dI/dF = -2 M00 etc.) against central
  // differences of the energy in the bead positions.
  Network net;
  net.box = {1000, 1000, 1000};
  net.filaments.push_back({{{400, 400, 400}, {454, 402, 401}}, {20}, {}});
  net.filaments.push_back({{{420, 380, 407}, {425, 434, 409}}, {20}, {}});
  MechanicsParams p;
  ExcludedVolume ev(net, p);
  const auto x = net.positions();
  ev.update(x);
  ASSERT_EQ(ev.num_elements(), 1u);
  std::vector<double> f(x.size(), 0.0);
  ev.add_forces(x, f);
  const auto fd = cqtest::fd_forces(ev, x, 1e-4);
  EXPECT_LT(cqtest::max_abs_diff(f, fd) / cqtest::max_abs(f), 1e-7);
}

// Structural measures of a configuration: radius of gyration and filament lengths by hand,
// the largest cluster (linkers and motors) and whether it spans the box.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/network_structure.hpp"
#include "support/networks.hpp"

using namespace cytoquake::analysis;

TEST(NetworkStructure, RadiusOfGyrationAndLengthsByHand) {
  cytoquake::sim::Network net = cqtest::cubic_box(1000.0);
  // Two beads 200 nm apart: Rg = 100 nm; one filament of 3 cylinders of 20 monomers (2.7 nm).
  net.filaments.push_back(cqtest::straight_filament({400, 500, 500}, {1, 0, 0}, 1, 200.0, 10));
  net.filaments.push_back(cqtest::straight_filament({400, 500, 500}, {1, 0, 0}, 1, 200.0, 30));
  EXPECT_DOUBLE_EQ(radius_of_gyration(net), 100.0);
  const cytoquake::sim::MechanicsParams p;
  const auto l = filament_lengths(net, p);
  ASSERT_EQ(l.size(), 2u);
  EXPECT_DOUBLE_EQ(l[0], 10 * p.monomer_length);
  EXPECT_DOUBLE_EQ(l[1], 30 * p.monomer_length);
  const NetworkStructure s = network_structure(net, p);
  EXPECT_DOUBLE_EQ(s.filament_length_mean_nm, 20 * p.monomer_length);
  EXPECT_DOUBLE_EQ(s.filament_length_sd_nm, 10 * p.monomer_length);
  EXPECT_TRUE(std::isnan(radius_of_gyration(cqtest::cubic_box(1000.0))));
  EXPECT_TRUE(std::isnan(network_structure(cqtest::cubic_box(1000.0), p).filament_length_mean_nm));
}

TEST(NetworkStructure, LargestClusterAndSpanning) {
  using cytoquake::sim::Linker;
  using cytoquake::sim::Motor;
  cytoquake::sim::Network net = cqtest::cubic_box(1000.0);
  // Three filaments that together reach every wall pair: along x, y and z through the box.
  net.filaments.push_back(cqtest::straight_filament({50, 500, 500}, {1, 0, 0}, 9, 100.0));
  net.filaments.push_back(cqtest::straight_filament({500, 50, 520}, {0, 1, 0}, 9, 100.0));
  net.filaments.push_back(cqtest::straight_filament({520, 520, 50}, {0, 0, 1}, 9, 100.0));
  net.filaments.push_back(cqtest::straight_filament({300, 300, 300}, {1, 0, 0}, 1, 100.0));
  net.linkers.push_back(Linker{{0, 4, 0.5}, {1, 4, 0.5}, 35.0});
  const cytoquake::sim::MechanicsParams p;
  NetworkStructure s = network_structure(net, p);
  EXPECT_EQ(s.largest_cluster, 2u);
  EXPECT_FALSE(s.largest_cluster_spans);  // no bead near the z walls
  EXPECT_EQ(s.linker_graph_components, 3u);
  net.motors.push_back(Motor{{1, 4, 0.5}, {2, 4, 0.5}, 200.0, 20, 3.0});  // a motor joins the third
  s = network_structure(net, p);
  EXPECT_EQ(s.largest_cluster, 3u);
  EXPECT_TRUE(s.largest_cluster_spans);
  EXPECT_EQ(s.linker_graph_components, 3u);  // the linker-only graph ignores the motor
  EXPECT_FALSE(spans_box(net, {}));
}

// (De)polymerisation: growth within a cylinder, splitting at a full cylinder, removal of
// one-monomer end cylinders, binding sites that keep their points, unbinding of sites whose
// monomer is lost, stable bead ids, and the minimal filament.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/chemistry/filament_dynamics.hpp"
#include "sim/core/network.hpp"

using namespace cytoquake::sim;

namespace {

constexpr double kTol = 1e-9;

// Filament 0 along x: cylinders of 19 and 20 monomers (plus end not full, minus end full);
// filament 1 parallel to it 35 nm away; one linker and one motor between them.
Network two_filaments() {
  Network net;
  net.box = {1000, 1000, 1000};
  net.filaments.push_back({{{400, 500, 500}, {454, 500, 500}, {505.3, 500, 500}}, {20, 19}, {}});
  net.filaments.push_back({{{400, 535, 500}, {454, 535, 500}}, {20}, {}});
  net.linkers.push_back({{0, 1, 0.5}, {1, 0, 0.5}, 35.0});
  net.motors.push_back({{0, 0, 0.25}, {1, 0, 0.9}, 40.0, 20, 2.0});
  net.assign_bead_ids();
  return net;
}

bool near(const Vec3& a, const Vec3& b) { return norm(a - b) < kTol; }

}  // namespace

TEST(FilamentDynamics, PlusEndGrowsThenSplits) {
  MechanicsParams p;
  Network net = two_filaments();
  const Vec3 linker_a = site_position(net, net.linkers[0].a);
  // 19 -> 20 monomers: the plus bead moves out by 2.7 nm, no new cylinder.
  EXPECT_FALSE(polymerize(net, 0, FilamentEnd::Plus, p));
  EXPECT_EQ(net.filaments[0].cylinder_monomers, (std::vector<std::int64_t>{20, 20}));
  EXPECT_TRUE(near(net.filaments[0].beads[2], {508.0, 500, 500}));
  EXPECT_TRUE(near(site_position(net, net.linkers[0].a), linker_a));  // the site did not move
  // Full: a new cylinder of one monomer and a new bead with a fresh id.
  const auto next = net.next_bead_id;
  EXPECT_TRUE(polymerize(net, 0, FilamentEnd::Plus, p));
  ASSERT_EQ(net.filaments[0].beads.size(), 4u);
  EXPECT_EQ(net.filaments[0].cylinder_monomers, (std::vector<std::int64_t>{20, 20, 1}));
  EXPECT_TRUE(near(net.filaments[0].beads[3], {510.7, 500, 500}));
  EXPECT_EQ(net.filaments[0].bead_ids.back(), next);
  EXPECT_EQ(net.next_bead_id, next + 1);
  EXPECT_TRUE(near(site_position(net, net.linkers[0].a), linker_a));
  EXPECT_NO_THROW(net.validate(p));
}

TEST(FilamentDynamics, MinusEndSplitShiftsSiteIndices) {
  MechanicsParams p;
  Network net = two_filaments();
  const Vec3 motor_a = site_position(net, net.motors[0].a);
  const Vec3 linker_a = site_position(net, net.linkers[0].a);
  EXPECT_TRUE(polymerize(net, 0, FilamentEnd::Minus, p));  // cylinder 0 was full
  EXPECT_EQ(net.filaments[0].cylinder_monomers, (std::vector<std::int64_t>{1, 20, 19}));
  EXPECT_TRUE(near(net.filaments[0].beads[0], {397.3, 500, 500}));
  EXPECT_EQ(net.motors[0].a.cylinder, 1u);
  EXPECT_EQ(net.linkers[0].a.cylinder, 2u);
  EXPECT_EQ(net.linkers[0].b.cylinder, 0u);  // the other filament is untouched
  EXPECT_TRUE(near(site_position(net, net.motors[0].a), motor_a));
  EXPECT_TRUE(near(site_position(net, net.linkers[0].a), linker_a));
  // Growing the new one-monomer cylinder keeps everything in place too.
  EXPECT_FALSE(polymerize(net, 0, FilamentEnd::Minus, p));
  EXPECT_EQ(net.filaments[0].cylinder_monomers[0], 2);
  EXPECT_TRUE(near(net.filaments[0].beads[0], {394.6, 500, 500}));
  EXPECT_NO_THROW(net.validate(p));
}

TEST(FilamentDynamics, DepolymerizationUndoesPolymerization) {
  MechanicsParams p;
  const Network start = two_filaments();
  for (FilamentEnd end : {FilamentEnd::Plus, FilamentEnd::Minus}) {
    Network net = start;
    for (int k = 0; k < 5; ++k) polymerize(net, 0, end, p);
    for (int k = 0; k < 5; ++k) {
      const auto gone = depolymerize(net, 0, end, p);
      EXPECT_TRUE(gone.linkers.empty() && gone.motors.empty());
    }
    ASSERT_EQ(net.filaments[0].beads.size(), start.filaments[0].beads.size());
    EXPECT_EQ(net.filaments[0].cylinder_monomers, start.filaments[0].cylinder_monomers);
    EXPECT_EQ(net.filaments[0].bead_ids, start.filaments[0].bead_ids);
    for (std::size_t b = 0; b < net.filaments[0].beads.size(); ++b)
      EXPECT_TRUE(near(net.filaments[0].beads[b], start.filaments[0].beads[b])) << b;
    EXPECT_NEAR(net.linkers[0].a.position, start.linkers[0].a.position, 1e-12);
    EXPECT_EQ(net.linkers[0].a.cylinder, start.linkers[0].a.cylinder);
    EXPECT_GT(net.next_bead_id, start.next_bead_id);  // the removed bead's id is not reused
    EXPECT_NO_THROW(net.validate(p));
  }
}

TEST(FilamentDynamics, LostMonomersUnbindTheirElements) {
  MechanicsParams p;
  Network net = two_filaments();
  // Put the linker's site on the last monomer of the plus-end cylinder.
  net.linkers[0].a.position = 0.99;
  const auto gone = depolymerize(net, 0, FilamentEnd::Plus, p);
  ASSERT_EQ(gone.linkers.size(), 1u);
  EXPECT_TRUE(net.linkers.empty());
  EXPECT_EQ(net.motors.size(), 1u);
  // Shrinking the minus-end cylinder to nothing unbinds the motor bound on it.
  for (int k = 0; k < 19; ++k) depolymerize(net, 0, FilamentEnd::Minus, p);
  EXPECT_TRUE(net.motors.empty());
  EXPECT_EQ(net.filaments[0].cylinder_monomers.front(), 1);
  EXPECT_TRUE(depolymerize(net, 0, FilamentEnd::Minus, p).motors.empty());  // removes the cylinder
  EXPECT_EQ(net.filaments[0].num_cylinders(), 1u);
  EXPECT_NO_THROW(net.validate(p));
}

TEST(FilamentDynamics, MinimalFilamentCannotDepolymerise) {
  MechanicsParams p;
  Network net;
  net.box = {1000, 1000, 1000};
  net.filaments.push_back({{{500, 500, 500}, {502.7, 500, 500}}, {1}, {}});
  net.assign_bead_ids();
  EXPECT_FALSE(can_depolymerize(net, 0));
  EXPECT_THROW(depolymerize(net, 0, FilamentEnd::Plus, p), std::logic_error);
  polymerize(net, 0, FilamentEnd::Plus, p);
  EXPECT_TRUE(can_depolymerize(net, 0));
}

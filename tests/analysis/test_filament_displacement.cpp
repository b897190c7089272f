// Filament displacements (SI, "Filament displacements") against known answers: a rigid
// translation perpendicular to a straight filament is its distance, an axial one 0; unequal
// bead counts follow the SI's extra triangles on the last bead; beads aligned by id (a new
// minus-end bead does not shift the filament by a cylinder); filaments matched by id.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/filament_displacement.hpp"
#include "support/networks.hpp"

using namespace cytoquake::analysis;
using cytoquake::sim::Filament;
using cytoquake::sim::Vec3;

namespace {

Filament with_ids(Filament f, std::uint64_t first) {
  f.bead_ids.clear();
  for (std::size_t i = 0; i < f.beads.size(); ++i) f.bead_ids.push_back(first + i);
  return f;
}

Filament translated(Filament f, const Vec3& by) {
  for (auto& b : f.beads) b += by;
  return f;
}

}  // namespace

TEST(FilamentDisplacement, RigidTranslationOfAStraightFilament) {
  const Filament x = with_ids(cqtest::straight_filament({100, 100, 100}, {1, 0, 0}, 4, 50.0), 0);
  EXPECT_NEAR(filament_displacement(x, translated(x, {0, 7.5, 0})), 7.5, 1e-12);
  EXPECT_NEAR(filament_displacement(x, translated(x, {0, 3.0, 4.0})), 5.0, 1e-12);
  // Along its own axis the area between the chains is 0 (the measure sees sideways motion).
  EXPECT_NEAR(filament_displacement(x, translated(x, {9.0, 0, 0})), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(filament_displacement(x, x), 0.0);
}

TEST(FilamentDisplacement, ExtraBeadsAreTriangulatedOnTheLastAlignedBead) {
  // x: 3 beads along x; y: the same moved by h in y, with one more bead at the plus end.
  // Area: the rectangle 100 x h plus the SI's extra triangle (x_2, y_2, y_3) = 50 h / 2.
  const double h = 6.0;
  const Filament x = with_ids(cqtest::straight_filament({0, 0, 0}, {1, 0, 0}, 2, 50.0), 10);
  Filament y = with_ids(translated(cqtest::straight_filament({0, 0, 0}, {1, 0, 0}, 3, 50.0), {0, h, 0}), 10);
  const double area = 100.0 * h + 0.5 * 50.0 * h;
  EXPECT_NEAR(filament_displacement(x, y), 2.0 * area / (100.0 + 150.0), 1e-12);
  // The reverse (the plus-end bead lost): the same area and lengths.
  EXPECT_NEAR(filament_displacement(y, x), 2.0 * area / (100.0 + 150.0), 1e-12);
}

TEST(FilamentDisplacement, BeadsAlignByIdNotByIndex) {
  // y gains a minus-end bead (a new id) and is otherwise x unmoved: only the new bead's
  // triangle (y_0, y_1 = x_0) against x_0 counts, which is degenerate, so d = 0. Aligned by
  // index the filament would look shifted by a cylinder.
  const Filament x = with_ids(cqtest::straight_filament({50, 0, 0}, {1, 0, 0}, 3, 50.0), 1);
  Filament y = with_ids(cqtest::straight_filament({0, 0, 0}, {1, 0, 0}, 4, 50.0), 0);
  y.bead_ids[0] = 99;
  EXPECT_NEAR(filament_displacement(x, y), 0.0, 1e-12);
  // Moved by h sideways as well: the rectangle 150 x h of the aligned beads and the new bead's
  // triangle (x_0, y_0, y_1), legs 50 and h, over the lengths 150 + 200.
  const double h = 8.0;
  for (auto& b : y.beads) b += Vec3{0, 0, h};
  EXPECT_NEAR(filament_displacement(x, y), 2.0 * (150.0 * h + 0.5 * 50.0 * h) / (150.0 + 200.0), 1e-12);
}

TEST(FilamentDisplacement, UndefinedAndMalformedCases) {
  const Filament x = with_ids(cqtest::straight_filament({0, 0, 0}, {1, 0, 0}, 2, 50.0), 0);
  EXPECT_TRUE(std::isnan(filament_displacement(x, with_ids(x, 100))));  // no shared bead
  Filament scrambled = x;
  std::swap(scrambled.bead_ids[0], scrambled.bead_ids[2]);
  EXPECT_THROW(filament_displacement(x, scrambled), std::invalid_argument);
  Filament short_ids = x;
  short_ids.bead_ids.pop_back();
  EXPECT_THROW(filament_displacement(x, short_ids), std::invalid_argument);
}

TEST(FilamentDisplacement, NetworkSumMatchesFilamentsByIdInAnyOrder) {
  cytoquake::sim::Network a = cqtest::cubic_box(1000.0);
  a.filaments.push_back(cqtest::straight_filament({100, 100, 100}, {1, 0, 0}, 3, 50.0));
  a.filaments.push_back(cqtest::straight_filament({100, 300, 100}, {1, 0, 0}, 3, 50.0));
  a.assign_bead_ids();
  cytoquake::sim::Network b = a;
  std::swap(b.filaments[0], b.filaments[1]);  // the order changes
  for (auto& x : b.filaments[0].beads) x += Vec3{0, 0, 2.0};
  for (auto& x : b.filaments[1].beads) x += Vec3{0, 0, 3.0};
  b.filaments.push_back(with_ids(cqtest::straight_filament({500, 500, 500}, {0, 1, 0}, 1), 1000));  // new
  const NetworkDisplacement d = network_displacement(a, b);
  ASSERT_EQ(d.per_filament_nm.size(), 3u);
  EXPECT_NEAR(d.per_filament_nm[0], 2.0, 1e-12);
  EXPECT_NEAR(d.per_filament_nm[1], 3.0, 1e-12);
  EXPECT_TRUE(std::isnan(d.per_filament_nm[2]));
  EXPECT_NEAR(d.total_nm, 5.0, 1e-12);
  EXPECT_EQ(d.matched, 2u);
}

// Element tensions (pN, > 0 stretched): T = k (l - l0) of each element's spring.
#include <gtest/gtest.h>

#include "sim/core/tensions.hpp"

using namespace cytoquake::sim;

TEST(Tensions, EveryElementIsItsSpring) {
  MechanicsParams p;
  Network net;
  net.box = {1000, 1000, 1000};
  // Filament 0: one cylinder of 20 monomers (54 nm) stretched to 55 nm; filament 1: 13
  // monomers (35.1 nm) compressed to 30 nm.
  net.filaments.push_back({{{100, 100, 100}, {155, 100, 100}}, {20}, {}});
  net.filaments.push_back({{{100, 140, 100}, {100, 170, 100}}, {13}, {}});
  // Sites 40 nm apart: a linker of rest length 35 and a motor of rest length 38 with 6.3
  // heads bound (k = 2.5 * 6.3).
  net.filaments.push_back({{{100, 300, 100}, {154, 300, 100}}, {20}, {}});
  net.filaments.push_back({{{100, 340, 100}, {154, 340, 100}}, {20}, {}});
  net.linkers.push_back({{2, 0, 0.25}, {3, 0, 0.25}, 35.0});
  net.motors.push_back({{2, 0, 0.25}, {3, 0, 0.25}, 38.0, 20, 6.3});
  const ElementTensions t = element_tensions(net, p);
  ASSERT_EQ(t.cylinders.size(), 4u);
  EXPECT_NEAR(t.cylinders[0], 100.0, 1e-12);
  EXPECT_NEAR(t.cylinders[1], -100.0 * 5.1, 1e-9);
  EXPECT_NEAR(t.linkers.at(0), 8.0 * 5.0, 1e-10);
  EXPECT_NEAR(t.motors.at(0), 2.5 * 6.3 * 2.0, 1e-10);
  EXPECT_EQ(t.cylinders[0], cylinder_tension(net.filaments[0], 0, p));
  EXPECT_EQ(spring_tension(2.0, 3.0, 4.0), -2.0);
}

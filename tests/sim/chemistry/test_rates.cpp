// Force-sensitive rates and the parallel cluster model against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/chemistry/chemistry_params.hpp"
#include "sim/chemistry/rates.hpp"

using namespace cytoquake::sim;

TEST(Rates, BrownianRatchet) {
  EXPECT_DOUBLE_EQ(ratchet_rate(10.0, 0.0, 1.5), 10.0);
  EXPECT_NEAR(ratchet_rate(10.0, 1.5, 1.5), 10.0 / std::exp(1.0), 1e-12);
  EXPECT_DOUBLE_EQ(ratchet_rate(10.0, -3.0, 1.5), 10.0);  // a pulled end grows at k0
}

TEST(Rates, LinkerSlipBond) {
  const ChemistryParams p;
  EXPECT_DOUBLE_EQ(linker_unbinding_rate(p, 0.0), 0.3);
  EXPECT_NEAR(linker_unbinding_rate(p, 17.2), 0.3 * std::exp(1.0), 1e-12);
  EXPECT_DOUBLE_EQ(linker_unbinding_rate(p, -5.0), 0.3);  // compression counts as zero
}

TEST(Rates, ParallelClusterModel) {
  const ChemistryParams p;
  const MotorRates m(p, 54.0, 20);
  EXPECT_NEAR(m.duty_ratio, 0.10526315789473685, 1e-15);
  EXPECT_NEAR(m.stepping_fraction, 0.8888888888888888, 1e-15);
  EXPECT_NEAR(m.walk0, 1.511111111111111, 1e-12);
  EXPECT_NEAR(m.unbind0, 0.48490874868359984, 1e-12);
  EXPECT_NEAR(MotorRates(p, 54.0, 15).unbind0, 0.6970919318794444, 1e-12);
  EXPECT_NEAR(MotorRates(p, 54.0, 25).unbind0, 0.3304833641944788, 1e-12);
  EXPECT_DOUBLE_EQ(motor_binding_rate(p, 20), 4.0);

  // N_bound(F) = min(N, rho N + beta F / N)
  EXPECT_NEAR(m.heads_bound(p, 20, 0.0), 2.1052631578947367, 1e-12);
  EXPECT_NEAR(m.heads_bound(p, 20, 10.0), 3.105263157894737, 1e-12);
  EXPECT_NEAR(m.heads_bound(p, 20, -10.0), 2.1052631578947367, 1e-12);
  EXPECT_DOUBLE_EQ(m.heads_bound(p, 20, 400.0), 20.0);

  // Stall: zero at and beyond F_stall; compression walks at k0.
  EXPECT_NEAR(m.walking(p, 0.0), 1.511111111111111, 1e-12);
  EXPECT_NEAR(m.walking(p, 50.0), 0.21587301587301588, 1e-12);
  EXPECT_DOUBLE_EQ(m.walking(p, 100.0), 0.0);
  EXPECT_DOUBLE_EQ(m.walking(p, 150.0), 0.0);
  EXPECT_NEAR(m.walking(p, -50.0), 1.511111111111111, 1e-12);

  // Catch bond with the 0.1 floor.
  EXPECT_NEAR(m.unbinding(p, 20, 0.0), 0.48490874868359984, 1e-12);
  EXPECT_NEAR(m.unbinding(p, 20, 10.0), 0.3755449860981581, 1e-12);
  EXPECT_NEAR(m.unbinding(p, 20, 200.0), 0.219271334345394, 1e-12);
  EXPECT_NEAR(m.unbinding(p, 20, 2000.0), 0.048490874868359984, 1e-12);
  EXPECT_NEAR(m.unbinding(p, 20, -30.0), 0.48490874868359984, 1e-12);
}

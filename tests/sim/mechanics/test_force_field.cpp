// The force field: per-term energies add up, forces are the gradient, non-finite energies
// name their term and element.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/network_json.hpp"
#include "sim/mechanics/force_field.hpp"
#include "support/networks.hpp"
#include "support/numerics.hpp"

using namespace cytoquake;
using namespace cytoquake::sim;

using cqtest::bundled_network;

TEST(ForceField, PerTermEnergiesSumToTotal) {
  const auto doc = bundled_network("network50.json");
  ForceField ff(doc.network, {});
  const auto x = doc.network.positions();
  const auto terms = ff.energy_by_term(x);
  ASSERT_EQ(terms.size(), 6u);
  const char* names[] = {"stretching", "bending", "linker", "motor", "excluded_volume", "boundary"};
  double sum = 0.0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    EXPECT_EQ(terms[i].name, names[i]);
    sum += terms[i].energy;
  }
  std::vector<double> f(x.size());
  const double total = ff.energy_and_forces(x, f);
  EXPECT_NEAR(total, sum, 1e-12 * std::abs(total));
  EXPECT_NEAR(ff.energy(x), total, 1e-12 * std::abs(total));
  // Forces are the sum of the terms' forces.
  std::vector<double> g(x.size(), 0.0);
  for (const auto& t : ff.terms()) t->add_forces(x, g);
  EXPECT_LT(cqtest::max_abs_diff(f, g), 1e-12 * cqtest::max_abs(f));
}

TEST(ForceField, EnergyByTermDoesNotDependOnTheCachedEvaluation) {
  // energy_by_term reuses the energies of an energy_and_forces call at the same x; the
  // energies must be the very numbers an uncached evaluation gives, and a different x must
  // not hit the cache.
  const auto doc = bundled_network("network50.json");
  const auto x = doc.network.positions();
  ForceField cached(doc.network, {});
  std::vector<double> f(x.size());
  cached.energy_and_forces(x, f);
  const auto a = cached.energy_by_term(x);
  ForceField fresh(doc.network, {});
  const auto b = fresh.energy_by_term(x);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].energy, b[i].energy) << a[i].name;
  EXPECT_EQ(fresh.energy(x), cached.energy_and_forces(x, f));
  auto y = x;
  y[0] += 0.5;
  const auto c = cached.energy_by_term(y);
  ForceField fresh_y(doc.network, {});
  const auto d = fresh_y.energy_by_term(y);
  EXPECT_NE(c[0].energy, a[0].energy);  // bead 0 is in a stretched cylinder
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_EQ(c[i].energy, d[i].energy) << c[i].name;
}

TEST(ForceField, FiniteDifferenceForcesOnTheBundledNetwork) {
  const auto doc = bundled_network("network50.json");
  ForceField ff(doc.network, {});
  auto x = doc.network.positions();
  std::vector<double> f(x.size());
  ff.energy_and_forces(x, f);
  // Spot-check 60 coordinates spread over the network, with the element lists frozen.
  double worst = 0.0;
  const double h = 1e-4;
  for (std::size_t i = 0; i < x.size(); i += x.size() / 60) {
    const double x0 = x[i];
    auto frozen_energy = [&] {
      double u = 0.0;
      for (const auto& t : ff.terms()) u += t->energy(x);
      return u;
    };
    ff.update(x);
    x[i] = x0 + h;
    const double up = frozen_energy();
    x[i] = x0 - h;
    const double dn = frozen_energy();
    x[i] = x0;
    worst = std::max(worst, std::abs(-(up - dn) / (2 * h) - f[i]));
  }
  EXPECT_LT(worst / cqtest::max_abs(f), 1e-6);
}

TEST(ForceField, NonFiniteEnergyNamesTermAndElement) {
  auto doc = bundled_network("two_filaments_linker.json");
  ForceField ff(doc.network, {});
  auto x = doc.network.positions();
  x[3 * 5 + 1] = std::numeric_limits<double>::quiet_NaN();  // filament 1, bead 1
  try {
    ff.energy(x);
    FAIL() << "expected NonFiniteEnergy";
  } catch (const NonFiniteEnergy& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'stretching'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("filament 1, cylinder 0"), std::string::npos) << msg;
  }
  std::vector<double> f(x.size());
  EXPECT_THROW(ff.energy_and_forces(x, f), NonFiniteEnergy);
}

TEST(ForceField, CoincidentBeadsAreReportedByTheExcludedVolume) {
  // Two cylinders crossing exactly: the excluded-volume integral diverges.
  Network net;
  net.box = {1000, 1000, 1000};
  net.filaments.push_back({{{473, 500, 500}, {527, 500, 500}}, {20}, {}});
  net.filaments.push_back({{{500, 473, 500}, {500, 527, 500}}, {20}, {}});
  ForceField ff(net, {});
  try {
    ff.energy(net.positions());
    FAIL() << "expected NonFiniteEnergy";
  } catch (const NonFiniteEnergy& e) {
    EXPECT_NE(std::string(e.what()).find("'excluded_volume'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("filament 0 cylinder 0 with filament 1 cylinder 0"), std::string::npos)
        << e.what();
  }
}

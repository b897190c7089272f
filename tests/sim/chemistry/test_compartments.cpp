// The compartment grid and diffusion by the NRM: geometry, conservation, relaxation to the
// uniform (multinomial) distribution, and the mean dynamics against the diffusion equation
// of the master equation's first moment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "sim/chemistry/compartments.hpp"
#include "sim/chemistry/next_reaction.hpp"

using namespace cytoquake::sim;

TEST(CompartmentGrid, GeometryAndNeighbors) {
  CompartmentGrid g({1000, 1500, 500}, 500);
  EXPECT_EQ(g.size(), 6u);
  EXPECT_EQ(g.dims()[1], 3u);
  EXPECT_EQ(g.index_of({10, 10, 10}), 0u);
  EXPECT_EQ(g.index_of({999, 1499, 499}), 5u);
  EXPECT_EQ(g.index_of({-5, 2000, 250}), g.index_of({0, 1499, 250}));
  EXPECT_EQ(g.neighbors(0).size(), 2u);  // +x, +y
  EXPECT_EQ(g.neighbors(g.index_of({10, 700, 10})).size(), 3u);
  EXPECT_THROW(CompartmentGrid({1000, 1200, 500}, 500), std::invalid_argument);
}

TEST(Diffusion, OneReactionPerCompartmentJumpsToAUniformNeighbor) {
  // The centre of 3 x 3 x 3 compartments has six neighbours: its one jump reaction has six
  // times the single-channel propensity, and its jumps split evenly between them.
  const CompartmentGrid g({1500, 1500, 1500}, 500);
  const std::size_t centre = g.index_of({750, 750, 750});
  std::vector<std::int64_t> start(g.size(), 0);
  start[centre] = 100000;
  std::mt19937_64 rng(4);
  DiffusionSystem sys(g, {2.0}, {start}, rng);
  ASSERT_EQ(sys.num_reactions(), g.size());
  EXPECT_DOUBLE_EQ(sys.propensity(sys.reaction(0, centre)), 2.0 * 100000 * 6);
  EXPECT_DOUBLE_EQ(sys.propensity(sys.reaction(0, 0)), 0.0);
  std::map<std::size_t, int> hits;
  const int jumps = 6000;
  for (int k = 0; k < jumps; ++k) {
    sys.fire(sys.reaction(0, centre));
    const auto hop = sys.last_hop();
    ASSERT_EQ(hop.from, centre);
    ++hits[hop.to];
    const auto deps = sys.dependents(sys.reaction(0, centre));
    ASSERT_EQ(deps.size(), 2u);
    EXPECT_EQ(deps[0], sys.reaction(0, centre));
    EXPECT_EQ(deps[1], sys.reaction(0, hop.to));
  }
  ASSERT_EQ(hits.size(), 6u);
  // Binomial(6000, 1/6) per neighbour: sd 28.9; 4 sd.
  for (const auto& [c, n] : hits) {
    EXPECT_NE(std::find(g.neighbors(centre).begin(), g.neighbors(centre).end(), c), g.neighbors(centre).end());
    EXPECT_NEAR(n, jumps / 6.0, 4.0 * std::sqrt(jumps / 6.0 * 5.0 / 6.0)) << c;
  }
  EXPECT_EQ(sys.total(0), 100000);
}

TEST(Diffusion, RelaxesToUniformAndConserves) {
  // 1 um box, 2x2x2 compartments of 500 nm; 8,000 copies start in one corner.
  const CompartmentGrid g({1000, 1000, 1000}, 500);
  const double D = 2.0e7;  // nm^2/s (20 um^2/s, G-actin)
  const double rate = D / (500.0 * 500.0);
  std::vector<std::int64_t> start(g.size(), 0);
  start[0] = 8000;
  std::mt19937_64 rng(1);
  DiffusionSystem sys(g, {rate}, {start}, rng);
  NextReactionMethod nrm(sys, rng);
  nrm.run_until(0.2);  // the slowest mode decays at 2 D/L^2 = 160/s
  double var = 0.0;
  const int samples = 400;
  for (int i = 0; i < samples; ++i) {
    nrm.run_until(nrm.time() + 0.01);
    ASSERT_EQ(sys.total(0), 8000);
    for (std::size_t c = 0; c < g.size(); ++c) {
      const double d = static_cast<double>(sys.copies(0, c)) - 1000.0;
      var += d * d;
    }
  }
  var /= samples * static_cast<double>(g.size());
  // Multinomial: n p (1 - p) = 8000 * 1/8 * 7/8 = 875.
  EXPECT_NEAR(var, 875.0, 90.0);
}

TEST(Diffusion, MeanFollowsTheDiffusionEquation) {
  // A row of 4 compartments; the mean copy numbers obey dn_i/dt = k (n_{i-1} + n_{i+1} - 2 n_i)
  // with reflecting ends (exact for linear propensities). Compare at t = 2 / k.
  const CompartmentGrid g({2000, 500, 500}, 500);
  const double k = 3.0;
  const double t_end = 2.0 / k;
  // Reference: RK4 on the first-moment equations.
  std::vector<double> n{400, 0, 0, 0};
  auto deriv = [&](const std::vector<double>& m) {
    std::vector<double> d(4, 0.0);
    for (int i = 0; i < 4; ++i) {
      if (i > 0) d[i] += k * (m[i - 1] - m[i]);
      if (i < 3) d[i] += k * (m[i + 1] - m[i]);
    }
    return d;
  };
  const int steps = 4000;
  const double h = t_end / steps;
  for (int s = 0; s < steps; ++s) {
    auto a = deriv(n), b = n, c = n, e = n;
    for (int i = 0; i < 4; ++i) b[i] = n[i] + 0.5 * h * a[i];
    auto kb = deriv(b);
    for (int i = 0; i < 4; ++i) c[i] = n[i] + 0.5 * h * kb[i];
    auto kc = deriv(c);
    for (int i = 0; i < 4; ++i) e[i] = n[i] + h * kc[i];
    auto ke = deriv(e);
    for (int i = 0; i < 4; ++i) n[i] += h / 6.0 * (a[i] + 2 * kb[i] + 2 * kc[i] + ke[i]);
  }
  std::mt19937_64 rng(2);
  const int runs = 2000;
  std::vector<double> mean(4, 0.0);
  for (int r = 0; r < runs; ++r) {
    DiffusionSystem sys(g, {k}, {{400, 0, 0, 0}}, rng);
    NextReactionMethod nrm(sys, rng);
    nrm.run_until(t_end);
    for (int i = 0; i < 4; ++i) mean[i] += static_cast<double>(sys.copies(0, i)) / runs;
  }
  // Each compartment's count has sd below sqrt(400 * 1/4) = 10; the mean over 2000 runs ~0.25.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(mean[i], n[i], 1.25) << i;
}

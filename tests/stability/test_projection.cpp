// The projection of a motion onto the modes: a displacement along one mode gives its eigenvalue.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "sim/mechanics/force_field.hpp"
#include "support/slepc_environment.hpp"
#include "stability/hessian.hpp"
#include "stability/measures.hpp"
#include "stability/modes.hpp"
#include "stability/projection.hpp"
#include "stability/slepc_session.hpp"
#include "stability/spacings.hpp"

using namespace cytoquake;
using namespace cytoquake::stability;

TEST(Projection, DisplacementAlongOneModeGivesItsEigenvalue) {
  sim::Network net;
  net.box = {1000, 1000, 1000};
  net.filaments.push_back({{{400, 400, 400}, {454, 405, 401}, {505, 420, 398}, {560, 418, 405}}, {20, 20, 20}, {}});
  net.filaments.push_back({{{430, 440, 400}, {470, 470, 410}, {500, 515, 420}}, {20, 19}, {}});
  net.linkers.push_back({{0, 1, 0.3}, {1, 0, 0.6}, 30.0});
  sim::ForceField ff(net, {});
  const auto x = net.positions();
  const BlockHessian h = assemble_hessian(ff, x);
  const ModeSet m = full_modes(h, true);
  const std::size_t n = h.dofs();
  for (std::size_t k : {std::size_t{3}, n / 2, n - 1}) {
    std::vector<double> d(m.vectors.begin() + k * n, m.vectors.begin() + (k + 1) * n);
    for (double& v : d) v *= -7.5;  // any length and sign
    const MotionProjection p = project_motion(d, h, m.eigenvalues, m.ipr, m.vectors, 1e-8, 40.0);
    EXPECT_NEAR(p.lambda_p, m.eigenvalues[k], 1e-9 * std::max(1.0, std::abs(m.eigenvalues[k]))) << k;
    EXPECT_NEAR(p.dHd, m.eigenvalues[k], 1e-9 * std::max(1.0, std::abs(m.eigenvalues[k]))) << k;
    EXPECT_NEAR(p.captured_weight, 1.0, 1e-12);
    EXPECT_NEAR(std::abs(p.dk[k]), 1.0, 1e-12);
  }
  // A random displacement: the full spectrum captures all of it and lambda_P = d^T H d.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> d(n);
  for (double& v : d) v = g(rng);
  const MotionProjection p = project_motion(d, h, m.eigenvalues, m.ipr, m.vectors, 1e-8, 40.0);
  EXPECT_NEAR(p.captured_weight, 1.0, 1e-10);
  EXPECT_NEAR(p.lambda_p, p.dHd, 1e-9 * std::abs(p.dHd));
  EXPECT_GT(p.n_soft, 0.0);
  EXPECT_THROW(project_motion(std::vector<double>(n, 0.0), h, m.eigenvalues, m.ipr, m.vectors, 0, 40),
               std::invalid_argument);
}

TEST(Projection, SumsOverModesAreUndefinedForAPartialSpectrum) {
  sim::Network net;
  net.box = {1000, 1000, 1000};
  net.filaments.push_back({{{400, 400, 400}, {454, 405, 401}, {505, 420, 398}, {560, 418, 405}}, {20, 20, 20}, {}});
  sim::ForceField ff(net, {});
  const BlockHessian h = assemble_hessian(ff, net.positions());
  const ModeSet m = full_modes(h, true);
  const std::size_t n = h.dofs(), kept = 5;
  std::mt19937_64 rng(8);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> d(n);
  for (double& v : d) v = g(rng);
  const std::span<const double> ev(m.eigenvalues.data(), kept), ipr(m.ipr.data(), kept),
      vec(m.vectors.data(), kept * n);
  const MotionProjection part = project_motion(d, h, ev, ipr, vec, 1e-8, 40.0);
  EXPECT_LT(part.captured_weight, 1.0 - 1e-6);
  EXPECT_TRUE(std::isnan(part.lambda_p));
  EXPECT_TRUE(std::isnan(part.n_soft));
  EXPECT_TRUE(std::isnan(part.n_stiff));
  EXPECT_TRUE(std::isnan(part.soft_stiff_ratio));
  EXPECT_GT(part.dHd, 0.0);  // exact whatever the modes
  // The full spectrum with a stiff threshold above every mode: no stiff mode, so no ratio.
  const MotionProjection full = project_motion(d, h, m.eigenvalues, m.ipr, m.vectors, 1e-8, 1e30);
  EXPECT_FALSE(std::isnan(full.lambda_p));
  EXPECT_FALSE(std::isnan(full.n_soft));
  EXPECT_TRUE(std::isnan(full.n_stiff));
  EXPECT_TRUE(std::isnan(full.soft_stiff_ratio));
}

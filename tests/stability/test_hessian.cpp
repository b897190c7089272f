// Hessian assembly: exact spectra of simple chains, an analytic spring-network Hessian,
// colored against naive assembly, symmetry and zero modes, components, bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "io/network_json.hpp"
#include "sim/mechanics/force_field.hpp"
#include "support/slepc_environment.hpp"
#include "stability/crosscheck.hpp"
#include "stability/hessian.hpp"
#include "stability/modes.hpp"
#include "stability/slepc_session.hpp"
#include "support/networks.hpp"
#include "support/numerics.hpp"

using namespace cytoquake;
using namespace cytoquake::sim;
using namespace cytoquake::stability;

namespace {

MechanicsParams only_springs() {
  MechanicsParams p;
  p.filament_bending_eps = 0.0;
  p.excluded_volume_k = 0.0;
  p.boundary_eps = 0.0;
  return p;
}

// A straight filament of `beads` beads, full cylinders along x, in a 5 um box.
Network straight_network(int beads) {
  Network net = cqtest::cubic_box(5000.0);
  net.filaments.push_back(cqtest::straight_filament({100.0, 2500.0, 2500.0}, {1.0, 0.0, 0.0}, beads - 1));
  return net;
}

// Analytic Hessian of 1/2 k (|p_a - p_b| - l0)^2 with p = sum of weighted beads:
// d2U/dp2 = k [u u^T + (1 - l0/l)(I - u u^T)], spread onto beads with the site weights.
void add_spring_hessian(std::vector<double>& H, std::size_t n, const std::vector<std::pair<std::size_t, double>>& side,
                        const Vec3& pa, const Vec3& pb, double k, double l0) {
  const Vec3 d = pa - pb;
  const double l = norm(d);
  const Vec3 u = (1.0 / l) * d;
  double B[3][3];
  for (int m = 0; m < 3; ++m)
    for (int q = 0; q < 3; ++q) B[m][q] = k * (u[m] * u[q] + (1.0 - l0 / l) * ((m == q ? 1.0 : 0.0) - u[m] * u[q]));
  for (const auto& [ba, wa] : side)
    for (const auto& [bb, wb] : side)
      for (int m = 0; m < 3; ++m)
        for (int q = 0; q < 3; ++q) H[(3 * ba + m) * 3 * n + 3 * bb + q] += wa * wb * B[m][q];
}

}  // namespace

TEST(Hessian, StraightFilamentLongitudinalSpectrum) {
  // n beads, every cylinder at rest length, stretching only: eigenvalues 2K(1 - cos(pi m/n)),
  // m = 0..n-1, along the filament, and 2n zero transverse modes.
  const int n = 12;
  const MechanicsParams p = only_springs();
  const Network net = straight_network(n);
  ForceField ff(net, p);
  const auto x = net.positions();
  const BlockHessian H = assemble_hessian(ff, x);
  const ModeSet m = full_modes(H);
  ASSERT_EQ(m.converged, 3 * n);
  std::vector<double> expected(3 * n, 0.0);
  for (int k = 0; k < n; ++k) expected[k] = 2.0 * p.filament_stretching_k * (1.0 - std::cos(std::numbers::pi * k / n));
  std::sort(expected.begin(), expected.end());
  for (int k = 0; k < 3 * n; ++k) EXPECT_NEAR(m.eigenvalues[k], expected[k], 1e-6 * p.filament_stretching_k) << k;
}

TEST(Hessian, SpringNetworkMatchesAnalyticHessian) {
  const MechanicsParams p = only_springs();
  Network net;
  net.box = {1000, 1000, 1000};
  // Two stretched/compressed cylinders joined by a stretched linker and a compressed motor.
  net.filaments.push_back({{{400, 400, 400}, {457, 401, 399}}, {20}, {}});
  net.filaments.push_back({{{410, 430, 420}, {455, 445, 430}}, {19}, {}});
  net.linkers.push_back({{0, 0, 0.3}, {1, 0, 0.6}, 30.0});
  net.motors.push_back({{0, 0, 0.9}, {1, 0, 0.1}, 60.0, 20, 4.5});
  ForceField ff(net, p);
  const auto x = net.positions();
  const BlockHessian H = assemble_hessian(ff, x);
  const std::size_t nb = 4;
  std::vector<double> ref(9 * nb * nb, 0.0);
  auto r = [&](std::size_t i) { return bead(x, i); };
  add_spring_hessian(ref, nb, {{0, 1.0}, {1, -1.0}}, r(0), r(1), p.filament_stretching_k, 54.0);
  add_spring_hessian(ref, nb, {{2, 1.0}, {3, -1.0}}, r(2), r(3), p.filament_stretching_k, 19 * 2.7);
  add_spring_hessian(ref, nb, {{0, 0.7}, {1, 0.3}, {2, -0.4}, {3, -0.6}}, 0.7 * r(0) + 0.3 * r(1),
                     0.4 * r(2) + 0.6 * r(3), p.linker_stretching_k, 30.0);
  add_spring_hessian(ref, nb, {{0, 0.1}, {1, 0.9}, {2, -0.9}, {3, -0.1}}, 0.1 * r(0) + 0.9 * r(1),
                     0.9 * r(2) + 0.1 * r(3), p.motor_head_stretching_k * 4.5, 60.0);
  double worst = 0.0;
  for (std::size_t i = 0; i < 3 * nb; ++i)
    for (std::size_t j = 0; j < 3 * nb; ++j) worst = std::max(worst, std::abs(H.at(i, j) - ref[i * 3 * nb + j]));
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(H.asymmetry, 1e-9);
}

TEST(Hessian, ColoredMatchesNaiveOnTheBundledNetwork) {
  const auto doc = io::read_network(std::string(CYTOQUAKE_DATA_DIR) + "/networks/network50.json", {});
  ForceField ff(doc.network, {});
  const auto x = doc.network.positions();
  const BlockHessian c = assemble_hessian(ff, x, {HessianMethod::Colored});
  const BlockHessian nv = assemble_hessian(ff, x, {HessianMethod::Naive});
  ASSERT_EQ(c.col, nv.col);
  double largest = 0.0, diff = 0.0;
  for (std::size_t k = 0; k < c.blocks.size(); ++k) {
    largest = std::max(largest, std::abs(nv.blocks[k]));
    diff = std::max(diff, std::abs(c.blocks[k] - nv.blocks[k]));
  }
  EXPECT_LT(diff, 1e-9 * largest);
  EXPECT_EQ(nv.outside_pattern, 0.0);  // nothing outside the element structure changes
  EXPECT_GT(c.colors, 1u);
  EXPECT_LT(c.colors, 100u);
  EXPECT_LT(c.force_evaluations, nv.force_evaluations * ff.terms().size() * doc.network.num_beads());
}

TEST(Hessian, SymmetricWithTranslationZeroModes) {
  MechanicsParams p;
  p.boundary_eps = 0.0;  // walls break translation invariance
  const auto doc = io::read_network(std::string(CYTOQUAKE_DATA_DIR) + "/networks/network50.json", p);
  ForceField ff(doc.network, p);
  const auto x = doc.network.positions();
  const BlockHessian H = assemble_hessian(ff, x);
  for (std::size_t r = 0; r < H.dofs(); r += 37)
    for (std::size_t c = 0; c < H.dofs(); c += 11) ASSERT_EQ(H.at(r, c), H.at(c, r));
  EXPECT_LT(H.asymmetry, 1e-6);
  // H t = 0 for a uniform translation t, to the finite-difference noise.
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> t(H.dofs(), 0.0), y(H.dofs());
    for (std::size_t i = axis; i < t.size(); i += 3) t[i] = 1.0;
    H.multiply(t, y);
    EXPECT_LT(cqtest::max_abs(y), 1e-6 * H.frobenius) << "axis " << axis;
  }
}

TEST(Hessian, ComponentsAndIpr) {
  // Two far-apart straight filaments: two components, each with its own zero modes.
  MechanicsParams p = only_springs();
  Network net = straight_network(5);
  Network other = straight_network(4);
  for (auto& b : other.filaments[0].beads) b.y += 1000.0;
  net.filaments.push_back(other.filaments[0]);
  ForceField ff(net, p);
  const BlockHessian H = assemble_hessian(ff, net.positions());
  std::size_t count = 0;
  connected_components(H, &count);
  EXPECT_EQ(count, 2u);
  const ModeSet m = full_modes(H, true);
  EXPECT_EQ(m.num_components, 2u);
  ASSERT_EQ(m.eigenvalues.size(), 27u);
  // The stored vectors give the same IPRs: each mode's own, or for the modes of a degenerate
  // cluster of one component (here the free transverse motions, all at 0) the participation
  // of their subspace per mode, m / sum_d P_dd^2.
  const double gap = kRoundingGap * H.frobenius;
  std::size_t clustered = 0;
  for (std::size_t k = 0; k < m.eigenvalues.size(); ++k) {
    EXPECT_GE(m.ipr[k], 1.0 - 1e-12);
    EXPECT_LE(m.ipr[k], 15.0 + 1e-9);
    EXPECT_LT(m.residuals[k], 1e-12);
    std::vector<double> p(27, 0.0);
    double size = 0.0;
    for (std::size_t j = 0; j < m.eigenvalues.size(); ++j) {
      if (m.component[j] != m.component[k]) continue;
      // j is in k's cluster when a chain of same-component gaps below `gap` joins them.
      const double lo = std::min(m.eigenvalues[j], m.eigenvalues[k]), hi = std::max(m.eigenvalues[j], m.eigenvalues[k]);
      bool joined = true;
      double prev = lo;
      for (std::size_t i = 0; i < m.eigenvalues.size(); ++i) {
        if (m.component[i] != m.component[k] || m.eigenvalues[i] < lo || m.eigenvalues[i] > hi) continue;
        if (m.eigenvalues[i] - prev > gap) joined = false;
        prev = m.eigenvalues[i];
      }
      if (!joined) continue;
      size += 1.0;
      for (std::size_t d = 0; d < 27; ++d) p[d] += m.vectors[j * 27 + d] * m.vectors[j * 27 + d];
    }
    double sum_p2 = 0.0;
    for (double x : p) sum_p2 += x * x;
    if (size > 1.0) ++clustered;
    EXPECT_NEAR(size / sum_p2, m.ipr[k], 1e-9 * m.ipr[k]) << k;
    if (size == 1.0) {
      EXPECT_NEAR(inverse_participation_ratio(&m.vectors[k * 27], 27), m.ipr[k], 1e-9 * m.ipr[k]);
    }
  }
  EXPECT_GT(clustered, 0u);
}

TEST(Hessian, BadInputs) {
  Network empty;
  empty.box = {100, 100, 100};
  ForceField ff(empty, {});
  EXPECT_THROW(assemble_hessian(ff, {}), std::invalid_argument);
  const Network net = straight_network(3);
  ForceField ff2(net, {});
  EXPECT_THROW(assemble_hessian(ff2, net.positions(), {HessianMethod::Colored, 0.0}), std::invalid_argument);
  EXPECT_THROW(assemble_hessian(ff2, net.positions(), {HessianMethod::Colored, -1e-4}), std::invalid_argument);
  EXPECT_THROW(hessian_method_from_string("dense"), std::invalid_argument);
}

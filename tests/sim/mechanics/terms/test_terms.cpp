// Force-term tests in the style of LAMMPS's force-style tests: reference energies for
// hand-computed geometries, central finite-difference forces on random configurations,
// translation invariance, and one-element versus bulk evaluation.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <memory>
#include <numbers>
#include <random>

#include "sim/mechanics/force_field.hpp"
#include "sim/core/network.hpp"
#include "sim/mechanics/terms/boundary_repulsion.hpp"
#include "sim/mechanics/terms/excluded_volume.hpp"
#include "sim/mechanics/terms/filament_bending.hpp"
#include "sim/mechanics/terms/filament_stretching.hpp"
#include "sim/mechanics/terms/linker_stretching.hpp"
#include "sim/mechanics/terms/motor_stretching.hpp"
#include "support/networks.hpp"
#include "support/numerics.hpp"

using namespace cytoquake::sim;
using cqtest::fd_forces;
using cqtest::max_abs;
using cqtest::max_abs_diff;

namespace {

constexpr double kBox = 1000.0;

// random_small_network with one bead near a wall, so that the boundary term is exercised.
Network network_near_wall(std::mt19937_64& rng, int trial) {
  Network net = cqtest::random_small_network(rng);
  net.filaments[0].beads[0] = {6.0 + trial, 420.0, 500.0};
  return net;
}

// The force field's own term list: every term, built from one network and parameter set.
std::span<const std::unique_ptr<ForceTerm>> all_terms(std::unique_ptr<ForceField>& holder, const Network& net,
                                                      const MechanicsParams& p) {
  holder = std::make_unique<ForceField>(net, p);
  return holder->terms();
}

Network single_cylinder(Vec3 a, Vec3 b, std::int64_t monomers) {
  Network n;
  n.box = {kBox, kBox, kBox};
  n.filaments.push_back({{a, b}, {monomers}, {}});
  return n;
}

}  // namespace

TEST(FilamentStretching, ReferenceEnergyAndForce) {
  MechanicsParams p;
  // 20 monomers: l0 = 54 nm, stretched to 55 nm: U = 1/2 * 100 * 1^2 = 50 pN nm, |F| = 100 pN.
  const Network net = single_cylinder({100, 100, 100}, {155, 100, 100}, 20);
  FilamentStretching t(net, p);
  const auto x = net.positions();
  EXPECT_DOUBLE_EQ(t.energy(x), 50.0);
  std::vector<double> f(x.size(), 0.0);
  t.add_forces(x, f);
  EXPECT_DOUBLE_EQ(f[0], 100.0);  // pulled towards the other bead
  EXPECT_DOUBLE_EQ(f[3], -100.0);
  // 13 monomers, compressed: l0 = 35.1 nm at l = 30 nm: U = 50 * 5.1^2.
  const Network net2 = single_cylinder({100, 100, 100}, {100, 130, 100}, 13);
  FilamentStretching t2(net2, p);
  EXPECT_NEAR(t2.energy(net2.positions()), 0.5 * 100.0 * 5.1 * 5.1, 1e-9);
}

TEST(FilamentBending, ReferenceEnergies) {
  MechanicsParams p;
  Network net;
  net.box = {kBox, kBox, kBox};
  // Right angle: eps (1 - cos 90) = eps.
  net.filaments.push_back({{{100, 100, 100}, {154, 100, 100}, {154, 154, 100}}, {20, 20}, {}});
  // 60-degree deflection: eps (1 - 1/2); straight: 0.
  const double c = std::cos(std::numbers::pi / 3), s = std::sin(std::numbers::pi / 3);
  net.filaments.push_back({{{100, 300, 100}, {154, 300, 100}, {154 + 54 * c, 300 + 54 * s, 100}}, {20, 20}, {}});
  net.filaments.push_back({{{100, 500, 100}, {154, 500, 100}, {208, 500, 100}}, {20, 20}, {}});
  FilamentBending t(net, p);
  const auto x = net.positions();
  ASSERT_EQ(t.num_elements(), 3u);
  EXPECT_NEAR(t.element_energy(x, 0), 1344.0, 1e-9);
  EXPECT_NEAR(t.element_energy(x, 1), 672.0, 1e-9);
  EXPECT_NEAR(t.element_energy(x, 2), 0.0, 1e-12);
}

TEST(LinkerAndMotorStretching, ReferenceEnergies) {
  MechanicsParams p;
  Network net;
  net.box = {kBox, kBox, kBox};
  net.filaments.push_back({{{100, 100, 100}, {154, 100, 100}}, {20}, {}});
  net.filaments.push_back({{{100, 140, 100}, {154, 140, 100}}, {20}, {}});
  // Sites at x = 100 + 0.25*54 on both: l = 40; linker l0 = 35: U = 1/2 * 8 * 25 = 100.
  net.linkers.push_back({{0, 0, 0.25}, {1, 0, 0.25}, 35.0});
  // Motor: k = 2.5 * 6.3 = 15.75, l = 40, l0 = 38: U = 1/2 * 15.75 * 4 = 31.5.
  net.motors.push_back({{0, 0, 0.25}, {1, 0, 0.25}, 38.0, 20, 6.3});
  const auto x = net.positions();
  LinkerStretching lk(net, p);
  MotorStretching mt(net, p);
  EXPECT_NEAR(lk.energy(x), 100.0, 1e-10);
  EXPECT_NEAR(mt.energy(x), 31.5, 1e-10);
  // The linker force (40 pN along y) is split 3/4 : 1/4 between the cylinder's beads.
  std::vector<double> f(x.size(), 0.0);
  lk.add_forces(x, f);
  EXPECT_NEAR(f[1], 0.75 * 40.0, 1e-10);
  EXPECT_NEAR(f[4], 0.25 * 40.0, 1e-10);
  EXPECT_NEAR(f[7], -0.75 * 40.0, 1e-10);
  EXPECT_NEAR(f[10], -0.25 * 40.0, 1e-10);
}

TEST(BoundaryRepulsion, ReferenceEnergy) {
  MechanicsParams p;
  const Network net = single_cylinder({10, 500, 997}, {60, 500, 997}, 19);
  BoundaryRepulsion t(net, p);
  const auto x = net.positions();
  const double lam = 2.7, eps = 41.0;
  auto wall = [&](double d) { return eps * std::exp(-d / lam); };
  const double b0 = wall(10) + wall(990) + 2 * wall(500) + wall(997) + wall(3);
  EXPECT_NEAR(t.element_energy(x, 0), b0, 1e-12 * b0);
  std::vector<double> f(x.size(), 0.0);
  t.add_forces(x, f);
  EXPECT_NEAR(f[2], -(wall(3) - wall(997)) / lam, 1e-12);  // pushed away from the z = L wall
}

// Walls beyond kBoundaryRange screening lengths are left out, nearer ones are as before.
TEST(BoundaryRepulsion, WallsBeyondTheRangeAreLeftOut) {
  MechanicsParams p;
  const double lam = 2.7, eps = 41.0, reach = kBoundaryRange * lam;
  auto wall = [&](double d) { return eps * std::exp(-d / lam); };
  // Bead 0 just inside the range of the x = 0 wall, bead 1 just beyond it; both far from
  // every other wall.
  const Network net = single_cylinder({reach - 0.01, 500, 500}, {reach + 0.01, 500, 500}, 1);
  BoundaryRepulsion t(net, p);
  const auto x = net.positions();
  EXPECT_DOUBLE_EQ(t.element_energy(x, 0), wall(reach - 0.01));
  EXPECT_GT(t.element_energy(x, 0), 0.0);
  EXPECT_EQ(t.element_energy(x, 1), 0.0);
  std::vector<double> f(x.size(), 0.0);
  t.add_forces(x, f);
  EXPECT_DOUBLE_EQ(f[0], wall(reach - 0.01) / lam);
  for (std::size_t i = 1; i < f.size(); ++i) EXPECT_EQ(f[i], 0.0) << i;
}

TEST(AllTerms, FiniteDifferenceForcesOnRandomConfigurations) {
  MechanicsParams p;
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 5; ++trial) {
    const Network net = network_near_wall(rng, trial);
    std::unique_ptr<ForceField> ff;
    auto terms = all_terms(ff, net, p);
    const auto x = net.positions();
    for (auto& t : terms) {
      t->update(x);
      if (t->num_elements() == 0) continue;
      std::vector<double> f(x.size(), 0.0);
      t->add_forces(x, f);
      const auto fd = fd_forces(*t, x, 1e-4);
      const double scale = max_abs(f);
      ASSERT_GT(scale, 0.0) << t->name();
      EXPECT_LT(max_abs_diff(f, fd) / scale, 1e-6) << t->name() << " trial " << trial;
    }
  }
}

TEST(AllTerms, OneElementMatchesBulk) {
  MechanicsParams p;
  std::mt19937_64 rng(7);
  const Network net = cqtest::random_small_network(rng);
  std::unique_ptr<ForceField> ff;
  auto terms = all_terms(ff, net, p);
  const auto x = net.positions();
  for (auto& t : terms) {
    t->update(x);
    std::vector<double> fb(x.size(), 0.0), fe(x.size(), 0.0);
    const double ub = t->add_forces(x, fb);
    double ue = 0.0, ue2 = 0.0;
    for (std::size_t e = 0; e < t->num_elements(); ++e) {
      ue += t->add_element_forces(x, e, fe);
      ue2 += t->element_energy(x, e);
      // An element's forces touch only the beads it says it couples.
      std::vector<double> g(x.size(), 0.0);
      t->add_element_forces(x, e, g);
      std::vector<char> coupled(x.size() / 3, 0);
      const ElementBeads eb = t->element_beads(e);
      for (auto b : eb.beads()) coupled[b] = 1;
      for (std::size_t i = 0; i < g.size(); ++i)
        if (!coupled[i / 3]) {
          EXPECT_EQ(g[i], 0.0) << t->name() << " element " << e;
        }
    }
    EXPECT_NEAR(ub, ue, 1e-12 * std::max(1.0, std::abs(ub))) << t->name();
    EXPECT_NEAR(ub, t->energy(x), 1e-12 * std::max(1.0, std::abs(ub))) << t->name();
    EXPECT_NEAR(ub, ue2, 1e-12 * std::max(1.0, std::abs(ub))) << t->name();
    EXPECT_LT(max_abs_diff(fb, fe), 1e-12 * std::max(1.0, max_abs(fb))) << t->name();
  }
}

TEST(AllTerms, TranslationInvarianceAwayFromWalls) {
  MechanicsParams p;
  std::mt19937_64 rng(99);
  const Network net = cqtest::random_small_network(rng);
  std::unique_ptr<ForceField> ff;
  auto terms = all_terms(ff, net, p);
  auto x = net.positions();
  auto y = x;
  const Vec3 shift{37.25, -41.5, 12.125};
  for (std::size_t i = 0; i < y.size(); i += 3) {
    y[i] += shift.x;
    y[i + 1] += shift.y;
    y[i + 2] += shift.z;
  }
  for (auto& t : terms) {
    if (t->name() == "boundary") continue;  // the walls break translation invariance by design
    t->update(x);
    std::vector<double> fx(x.size(), 0.0), fy(x.size(), 0.0);
    const double ux = t->add_forces(x, fx);
    t->update(y);
    const double uy = t->add_forces(y, fy);
    EXPECT_NEAR(ux, uy, 1e-10 * std::max(1.0, std::abs(ux))) << t->name();
    EXPECT_LT(max_abs_diff(fx, fy), 1e-9 * std::max(1.0, max_abs(fx))) << t->name();
    // Internal forces sum to zero.
    Vec3 sum;
    for (std::size_t i = 0; i < fx.size(); i += 3) sum += Vec3{fx[i], fx[i + 1], fx[i + 2]};
    EXPECT_LT(norm(sum), 1e-9 * std::max(1.0, max_abs(fx))) << t->name();
  }
}

TEST(AllTerms, ZeroConstantDisablesTerm) {
  MechanicsParams p;
  p.filament_stretching_k = 0.0;
  p.filament_bending_eps = 0.0;
  p.linker_stretching_k = 0.0;
  p.motor_head_stretching_k = 0.0;
  p.excluded_volume_k = 0.0;
  p.boundary_eps = 0.0;
  std::mt19937_64 rng(3);
  const Network net = cqtest::random_small_network(rng);
  const auto x = net.positions();
  std::unique_ptr<ForceField> ff;
  for (auto& t : all_terms(ff, net, p)) {
    t->update(x);
    EXPECT_EQ(t->num_elements(), 0u) << t->name();
    EXPECT_EQ(t->energy(x), 0.0) << t->name();
  }
}

namespace {

// Central finite-difference Hessian of element e over its bead coordinates (row-major),
// from the element's own forces.
std::vector<double> fd_element_hessian(const ForceTerm& t, std::vector<double> x, std::size_t e, double h) {
  const ElementBeads eb = t.element_beads(e);
  std::vector<std::size_t> dof;
  for (auto b : eb.beads())
    for (std::size_t c = 0; c < 3; ++c) dof.push_back(3 * b + c);
  const std::size_t k = dof.size();
  std::vector<double> hess(k * k), f(x.size());
  for (std::size_t j = 0; j < k; ++j) {
    const double xj = x[dof[j]];
    for (int side = 0; side < 2; ++side) {
      std::fill(f.begin(), f.end(), 0.0);
      x[dof[j]] = xj + (side == 0 ? h : -h);
      t.add_element_forces(x, e, f);
      for (std::size_t i = 0; i < k; ++i) hess[i * k + j] += (side == 0 ? -1.0 : 1.0) * f[dof[i]] / (2.0 * h);
    }
    x[dof[j]] = xj;
  }
  return hess;
}

std::vector<double> curvature(const ForceTerm& t, std::span<const double> x, std::size_t e) {
  const std::size_t k = 3 * t.element_beads(e).count;
  std::vector<double> h(k * k, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(t.element_curvature(x, e, h)) << t.name();
  return h;
}

Eigen::MatrixXd as_matrix(const std::vector<double>& h) {
  const auto k = static_cast<Eigen::Index>(std::lround(std::sqrt(static_cast<double>(h.size()))));
  return Eigen::Map<const Eigen::MatrixXd>(h.data(), k, k);
}

// Of the symmetric part.
double smallest_eigenvalue(const std::vector<double>& h) {
  const Eigen::MatrixXd m = as_matrix(h);
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (m + m.transpose())).eigenvalues().minCoeff();
}

const ForceTerm& term_named(const ForceField& ff, std::string_view name) {
  for (const auto& t : ff.terms())
    if (t->name() == name) return *t;
  throw std::runtime_error("no term " + std::string(name));
}

}  // namespace

// The preconditioner needs every element curvature positive semi-definite (and symmetric).
TEST(AllTerms, CurvatureIsSymmetricPositiveSemiDefinite) {
  MechanicsParams p;
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 5; ++trial) {
    const Network net = network_near_wall(rng, trial);
    const ForceField ff(net, p);
    const auto x = net.positions();
    int with = 0;
    for (const auto& t : ff.terms()) {
      if (t->name() == "excluded_volume") {
        std::vector<double> h(144);
        EXPECT_FALSE(t->element_curvature(x, 0, h));
        continue;
      }
      ++with;
      for (std::size_t e = 0; e < t->num_elements(); ++e) {
        const auto h = curvature(*t, x, e);
        const Eigen::MatrixXd m = as_matrix(h);
        EXPECT_LE((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-14 * m.cwiseAbs().maxCoeff()) << t->name();
        EXPECT_GE(smallest_eigenvalue(h), -1e-10 * max_abs(h)) << t->name() << " element " << e;
      }
    }
    EXPECT_EQ(with, 5);
  }
}

// Where the element's energy is convex the curvature is its Hessian: stretched springs
// (filament, linker, motor), the walls, and a straight filament's bending.
TEST(AllTerms, CurvatureIsTheHessianWhereTheEnergyIsConvex) {
  MechanicsParams p;
  Network net;
  net.box = {kBox, kBox, kBox};
  // Straight filaments (theta = 0, where the bending energy is convex) of cylinders 56 nm
  // long against l0 = 54 nm (stretched); filament 0 starts near a wall.
  const Vec3 d0 = (1.0 / norm(Vec3{1, 0.3, 0.2})) * Vec3{1, 0.3, 0.2};
  net.filaments.push_back(cqtest::straight_filament({8, 420, 500}, d0, 3, 56.0));
  net.filaments.push_back(cqtest::straight_filament({400, 300, 480}, (1.0 / norm(Vec3{0.2, 1, 0.1})) * Vec3{0.2, 1, 0.1}, 3, 56.0));
  // Rest lengths below the site distances (about 30 and 200 nm apart): stretched.
  net.linkers.push_back({{0, 1, 0.25}, {1, 0, 0.75}, 1.0});
  net.motors.push_back({{0, 2, 0.5}, {1, 2, 0.5}, 1.0, 20, 6.3});
  const ForceField ff(net, p);
  const auto x = net.positions();
  for (const char* name : {"stretching", "bending", "linker", "motor", "boundary"}) {
    const ForceTerm& t = term_named(ff, name);
    ASSERT_GT(t.num_elements(), 0u) << name;
    for (std::size_t e = 0; e < t.num_elements(); ++e) {
      const auto h = curvature(t, x, e);
      const auto fd = fd_element_hessian(t, x, e, 1e-4);
      if (max_abs(fd) == 0.0)  // a bead beyond the walls' range: both exactly zero
        EXPECT_EQ(max_abs(h), 0.0) << name << " element " << e;
      else
        EXPECT_LT(max_abs_diff(h, fd), 1e-6 * max_abs(fd)) << name << " element " << e;
    }
  }
}

// Under compression the spring keeps its axial stiffness k n n^T and loses the negative
// transverse part; a bent filament's Gauss-Newton curvature differs from the Hessian by O(theta).
TEST(AllTerms, CurvatureUnderCompressionAndBending) {
  MechanicsParams p;
  const Vec3 a{500, 500, 500}, n = (1.0 / norm(Vec3{1, 2, 2})) * Vec3{1, 2, 2};
  {
    const Network net = single_cylinder(a, a + 50.0 * n, 20);  // l0 = 54 nm: compressed
    const ForceField ff(net, p);
    const ForceTerm& t = term_named(ff, "stretching");
    const auto x = net.positions();
    const auto h = curvature(t, x, 0);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(h[i * 6 + j], p.filament_stretching_k * n[i] * n[j], 1e-12 * p.filament_stretching_k);
    // The exact Hessian has a negative transverse eigenvalue k (1 - l0/l) there.
    EXPECT_LT(smallest_eigenvalue(fd_element_hessian(t, x, 0, 1e-4)), -0.05 * p.filament_stretching_k);
  }
  double previous = 0.0;
  for (double theta : {0.01, 0.02, 0.04}) {
    Network net;
    net.box = {kBox, kBox, kBox};
    Filament f;
    f.beads = {{400, 500, 500}, {454, 500, 500}, {454 + 54 * std::cos(theta), 500 + 54 * std::sin(theta), 500}};
    f.cylinder_monomers = {20, 20};
    net.filaments.push_back(f);
    const ForceField ff(net, p);
    const ForceTerm& t = term_named(ff, "bending");
    const auto x = net.positions();
    const auto fd = fd_element_hessian(t, x, 0, 1e-5);
    const double rel = max_abs_diff(curvature(t, x, 0), fd) / max_abs(fd);
    EXPECT_LT(rel, 2.0 * theta) << theta;
    if (previous > 0.0) {
      EXPECT_NEAR(rel / previous, 2.0, 0.2) << theta;  // first order in theta
    }
    previous = rel;
  }
}

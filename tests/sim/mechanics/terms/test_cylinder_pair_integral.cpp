// The excluded-volume double integral against an independent nested adaptive quadrature
// (long double, Gauss-Legendre nodes derived in the test), for parallel, collinear,
// crossing, skew, near-parallel and short cylinders; closed forms where they exist.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>

#include "sim/core/segment_distance.hpp"
#include "sim/mechanics/terms/cylinder_pair_integral.hpp"
#include "support/numerics.hpp"

using namespace cytoquake::sim;

namespace {

struct Geometry {
  const char* name;
  Vec3 ri, ai, rj, bj;  // cylinder i from ri to ri + ai, j from rj to rj + bj
};

double pair_I(const Geometry& g, bool moments = false) {
  return cylinder_pair_integral(g.ri - g.rj, g.ai, g.bj, moments).I;
}
double ref_I(const Geometry& g) {
  return static_cast<double>(cqtest::reference_pair_integral(g.ri - g.rj, g.ai, g.bj));
}

const Vec3 X{1, 0, 0}, Y{0, 1, 0}, Z{0, 0, 1};

std::vector<Geometry> hand_geometries() {
  const double L = 54.0;
  return {
      {"parallel side by side, d = 10", {0, 0, 0}, L * X, {0, 10, 0}, L * X},
      {"parallel side by side, d = 2", {0, 0, 0}, L * X, {0, 2, 0}, L * X},
      {"parallel offset by half a length", {0, 0, 0}, L * X, {27, 5, 0}, L * X},
      {"antiparallel", {0, 0, 0}, L * X, {L, 8, 0}, -L * X},
      {"collinear, gap 5", {0, 0, 0}, L * X, {L + 5, 0, 0}, L * X},
      {"collinear, gap 0.5", {0, 0, 0}, L * X, {L + 0.5, 0, 0}, L * X},
      {"collinear, opposite directions", {0, 0, 0}, L * X, {2 * L + 3, 0, 0}, -L * X},
      {"nearly collinear (1e-7 rad)", {0, 0, 0}, L * X, {L + 4, 0, 0}, L * Vec3{1, 1e-7, 0}},
      {"near-parallel (1e-6 rad)", {0, 0, 0}, L * X, {3, 6, 0}, L * Vec3{1, 1e-6, 0}},
      {"crossing at midpoints, d = 4", {-27, 0, 0}, L * X, {0, -27, 4}, L * Y},
      {"crossing at midpoints, d = 0.5", {-27, 0, 0}, L * X, {0, -27, 0.5}, L * Y},
      {"T-shape end near middle", {-27, 0, 0}, L * X, {0, 3, 0}, L * Y},
      {"skew", {0, 0, 0}, L * Vec3{0.6, 0.8, 0}, {10, -5, 7}, L * Vec3{0, 0.6, 0.8}},
      {"skew, far", {0, 0, 0}, L * Vec3{0.6, 0.8, 0}, {60, 45, 30}, L * Vec3{0.48, 0.6, 0.64}},
      {"short cylinder (1 monomer) near a long one", {0, 0, 0}, L * X, {20, 6, 1}, 2.7 * Vec3{0.6, 0.8, 0}},
      {"two short cylinders far apart", {0, 0, 0}, 2.7 * X, {0, 0, 48}, 2.7 * Y},
      {"unequal lengths, end to end at an angle", {0, 0, 0}, 30.0 * X, {33, 2, 0}, L * Vec3{0.8, 0.6, 0}},
  };
}

Vec3 unit(const Vec3& v) { return (1.0 / norm(v)) * v; }

}  // namespace

TEST(CylinderPairIntegral, MatchesIndependentQuadrature) {
  for (const auto& g : hand_geometries()) {
    const double ref = ref_I(g);
    const double got = pair_I(g);
    EXPECT_NEAR(got, ref, 1e-10 * ref) << g.name;
    // With moments requested the energy integral is the same to the tolerance.
    EXPECT_NEAR(pair_I(g, true), ref, 1e-10 * ref) << g.name;
  }
}

TEST(CylinderPairIntegral, ClosedFormCollinear) {
  // Collinear, end to end with gap g: I = (1/(6 L^2)) [1/g^2 - 2/(g+L)^2 + 1/(g+2L)^2].
  const double L = 54.0;
  for (double gap : {0.1, 1.0, 5.0, 50.0}) {
    const double exact =
        (1.0 / (6 * L * L)) * (1 / (gap * gap) - 2 / ((gap + L) * (gap + L)) + 1 / ((gap + 2 * L) * (gap + 2 * L)));
    const double got = cylinder_pair_integral(Vec3{0, 0, 0} - Vec3{L + gap, 0, 0}, L * X, L * X, true).I;
    EXPECT_NEAR(got, exact, 1e-11 * exact) << "gap " << gap;
  }
}

TEST(CylinderPairIntegral, ClosedFormParallel) {
  // Parallel, aligned, distance d: I = 2 int_0^1 (1 - u) / (L^2 u^2 + d^2)^2 du, in closed form
  // with w = L / d:  I = (1/d^4) [ atan(w)/w + 1/(1+w^2) - ... ] evaluated here via its antiderivative.
  const double L = 54.0;
  for (double d : {0.5, 3.0, 20.0}) {
    const double w = L / d;
    // int_0^1 du/(w^2u^2+1)^2 = [u/(2(w^2u^2+1)) + atan(wu)/(2w)] ;  int_0^1 u du/(w^2u^2+1)^2 = [ -1/(2w^2(w^2u^2+1))
    // ]
    const double i0 = 1.0 / (2 * (w * w + 1)) + std::atan(w) / (2 * w);
    const double i1 = -1.0 / (2 * w * w * (w * w + 1)) + 1.0 / (2 * w * w);
    const double exact = 2.0 * (i0 - i1) / (d * d * d * d);
    const double got = cylinder_pair_integral(Vec3{0, -d, 0}, L * X, L * X, true).I;
    EXPECT_NEAR(got, exact, 1e-11 * exact) << "d " << d;
  }
}

TEST(CylinderPairIntegral, SymmetricUnderExchange) {
  for (const auto& g : hand_geometries()) {
    const Geometry swapped{g.name, g.rj, g.bj, g.ri, g.ai};
    const double a = pair_I(g), b = pair_I(swapped);
    EXPECT_NEAR(a, b, 1e-10 * a) << g.name;
  }
}

TEST(CylinderPairIntegral, RandomGeometriesMatchReference) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-60.0, 60.0), len(2.7, 54.0);
  int checked = 0;
  while (checked < 25) {
    const Vec3 ri{0, 0, 0}, rj{u(rng), u(rng), u(rng)};
    const Vec3 ai = len(rng) * cqtest::random_unit(rng), bj = len(rng) * cqtest::random_unit(rng);
    if (segment_distance(ri, ai, rj, bj) < 0.3) continue;
    const Geometry g{"random", ri, ai, rj, bj};
    const double ref = ref_I(g);
    EXPECT_NEAR(pair_I(g, true), ref, 1e-10 * ref) << "random geometry " << checked;
    ++checked;
  }
}

TEST(CylinderPairIntegral, IntersectingCylindersGiveInfinity) {
  const double L = 54.0;
  EXPECT_TRUE(std::isinf(cylinder_pair_integral(Vec3{-27, 0, 0} - Vec3{0, -27, 0}, L * X, L * Y, true).I));
}

TEST(CylinderPairIntegral, EnergyIsTheSameNumberWithAndWithoutTheGradient) {
  // The energy alone and the energy with forces must be one function (line searches and
  // records compare values from both). The adaptive quadrature driven by I alone would stop
  // at other panels than when it also drives the moments (about 0.2% of such pairs differ
  // in the last digit); the pairs below include those, counted to show they are exercised.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tested = 0, adaptive_differs = 0;
  for (int k = 0; k < 20000; ++k) {
    const double la = 2.7 * (1.0 + 19.0 * u(rng)), lb = 2.7 * (1.0 + 19.0 * u(rng));
    const Vec3 a = la * cqtest::random_unit(rng);
    Vec3 b = lb * cqtest::random_unit(rng);
    if (k % 2) b = lb * unit(a + la * std::pow(10.0, -4.0 + 3.0 * u(rng)) * cqtest::random_unit(rng));
    const Vec3 P = 60.0 * u(rng) * cqtest::random_unit(rng);
    if (segment_distance(P, a, {0, 0, 0}, b) < 2.0) continue;
    ++tested;
    const CylinderPairIntegral with = cylinder_pair_integral(P, a, b, true);
    const CylinderPairIntegral without = cylinder_pair_integral(P, a, b, false);
    ASSERT_EQ(with.I, without.I) << k;
    if (!with.closed_form && cylinder_pair_integral_quadrature(P, a, b, false).I != with.I) ++adaptive_differs;
  }
  EXPECT_GT(tested, 15000);
  EXPECT_GT(adaptive_differs, 0);
}

// Compares the accepted closed-form results with the certified quadrature: I and the three
// gradient vectors to 1e-10 relative; keeps the count and the worst difference.
struct QuadratureAgreement {
  int accepted = 0;
  double worst = 0.0;
  void check(const Vec3& P, const Vec3& a, const Vec3& b, const CylinderPairIntegral& c, int which) {
    ++accepted;
    const CylinderPairIntegral q = cylinder_pair_integral_quadrature(P, a, b, true);
    const double rel[] = {std::abs(c.I - q.I) / q.I, norm(c.dP - q.dP) / norm(q.dP), norm(c.da - q.da) / norm(q.da),
                          norm(c.db - q.db) / norm(q.db)};
    for (double r : rel) {
      EXPECT_LT(r, 1e-10) << "pair " << which << ", P " << P.x << " " << P.y << " " << P.z;
      worst = std::max(worst, r);
    }
  }
  void record() const {
    ::testing::Test::RecordProperty("accepted", std::to_string(accepted));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3e", worst);
    ::testing::Test::RecordProperty("worst_relative_difference", buf);
  }
};

TEST(CylinderPairIntegral, ClosedFormAgreesWithQuadrature) {
  // Random pairs of the kinds the excluded volume meets (lengths 1 to 20 monomers, minimum
  // distances up to past the 50 nm cut-off, any orientation): wherever the closed form is
  // accepted, I and its gradient agree with the certified quadrature. The closed form
  // must also be the method for most of them (it is what makes the term fast).
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(-80.0, 80.0), len(2.7, 54.0);
  QuadratureAgreement agree;
  int tried = 0;
  while (tried < 4000) {
    const Vec3 P{u(rng), u(rng), u(rng)};
    const Vec3 a = len(rng) * cqtest::random_unit(rng), b = len(rng) * cqtest::random_unit(rng);
    const double dmin = segment_distance(P, a, Vec3{0, 0, 0}, b);
    if (dmin < 0.3 || dmin > 60.0) continue;
    ++tried;
    const CylinderPairIntegral c = cylinder_pair_integral(P, a, b, true);
    const CylinderPairIntegral e = cylinder_pair_integral(P, a, b, false);
    EXPECT_EQ(c.closed_form, e.closed_form);
    if (!c.closed_form) continue;
    // In closed form the energy alone and with its gradient are the same function, bit for
    // bit (the quadrature refines its panels for different integrands: equal to 1e-11).
    EXPECT_EQ(c.I, e.I);
    agree.check(P, a, b, c, tried);
  }
  EXPECT_GT(agree.accepted, 0.75 * tried) << agree.accepted << " of " << tried;
  agree.record();
}

TEST(CylinderPairIntegral, IllConditionedPairsUseTheQuadrature) {
  const double L = 54.0;
  // parallel (no closest points of the lines), collinear, and lines that cross far outside
  // the cylinders (Q0 = 0 with the segments 10 nm apart)
  for (const auto& [P, a, b] : {std::tuple{Vec3{0, -10, 0}, L * X, L * X}, std::tuple{Vec3{-L - 5, 0, 0}, L * X, L * X},
                                std::tuple{Vec3{-L - 10, 0, 0}, L * X, L * Y}}) {
    const CylinderPairIntegral c = cylinder_pair_integral(P, a, b, true);
    EXPECT_FALSE(c.closed_form);
    EXPECT_GT(c.panels, 0);
  }
  // crossing at the midpoints, 10 nm apart: u* = (1/2, 1/2), no cancellation at all
  const CylinderPairIntegral crossing = cylinder_pair_integral(Vec3{-27, 27, 10}, L * X, L * Y, true);
  EXPECT_TRUE(crossing.closed_form);
  const CylinderPairIntegral reference = cylinder_pair_integral_quadrature(Vec3{-27, 27, 10}, L * X, L * Y, true);
  EXPECT_NEAR(crossing.I, reference.I, 1e-12 * reference.I);
  EXPECT_LT(norm(crossing.da - reference.da), 1e-12 * norm(reference.da));
}

TEST(CylinderPairIntegral, NearParallelClosedFormAgreesWithQuadrature) {
  // Bundled filaments: angles from 0.05 to 6 degrees, side by side or staggered. Where the
  // closed form is accepted (its error bound covers the cancellation in s* and t*, a x b
  // being formed with compensated products), it agrees with the quadrature.
  std::mt19937_64 rng(91);
  std::uniform_real_distribution<double> ang(0.05 * M_PI / 180, 6.0 * M_PI / 180), off(-60.0, 60.0), gap(1.0, 45.0);
  QuadratureAgreement agree;
  const double L = 54.0;
  for (int k = 0; k < 2000; ++k) {
    const double th = ang(rng);
    const Vec3 a = L * X, b = L * Vec3{std::cos(th), std::sin(th) * 0.6, std::sin(th) * 0.8};
    const Vec3 P{off(rng), gap(rng), 0.3 * gap(rng)};
    if (segment_distance(P, a, Vec3{0, 0, 0}, b) < 0.5) continue;
    const CylinderPairIntegral c = cylinder_pair_integral(P, a, b, true);
    if (c.closed_form) agree.check(P, a, b, c, k);
  }
  // Bundles are where the closed form matters most in contracted networks.
  EXPECT_GT(agree.accepted, 1000);
  agree.record();
}

TEST(CylinderPairIntegral, LinesMeetingOutsideTheCylinders) {
  // The lines of the two cylinders pass within h = 0.05-3 nm of each other at a point u*
  // outside the parameter square, the cylinders themselves 2-50 nm apart (a tenth of the
  // pairs of a contracted C33 network). The formulas in Q0 cancel here; the forms in
  // q = Q - Q0 take over (edge_q_integrals) and must agree with the quadrature.
  std::mt19937_64 rng(2027);
  std::uniform_real_distribution<double> ang(20.0 * M_PI / 180, 160.0 * M_PI / 180), star(-1.5, 2.5), hd(0.05, 3.0),
      len(10.0, 54.0);
  QuadratureAgreement agree;
  int tried = 0;
  while (tried < 2000) {
    const double th = ang(rng);
    const Vec3 a = len(rng) * X, b = len(rng) * Vec3{std::cos(th), std::sin(th), 0.0};
    const double s = star(rng), t = star(rng);
    if (s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0) continue;
    const Vec3 P = t * b - s * a + hd(rng) * Z;  // r_i(s*) - r_j(t*) = h z
    const double dmin = segment_distance(P, a, Vec3{0, 0, 0}, b);
    if (dmin < 2.0 || dmin > 50.0) continue;
    ++tried;
    const CylinderPairIntegral c = cylinder_pair_integral(P, a, b, true);
    if (c.closed_form) agree.check(P, a, b, c, tried);
  }
  EXPECT_GT(agree.accepted, 0.9 * tried) << agree.accepted << " of " << tried;
  agree.record();
}

TEST(CylinderPairIntegral, DistantPairsTheClosedFormRefusesUseTheTensorRule) {
  // Bundled filaments at least kTensorRuleDistanceRatio of the longer length apart, angles
  // 0.01 to 6 degrees, any stagger, lengths 1 to 20 monomers, and as many 54 nm pairs just
  // beyond that distance (where the rule needs the most nodes and errs the most): the closed
  // form refuses many of them (u* lies far outside the square); the tensor Gauss rule takes
  // those, and I and its gradient agree with the certified quadrature. The energy alone is the
  // same number as with the gradient.
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> ang(0.01 * M_PI / 180, 6.0 * M_PI / 180), off(-70.0, 70.0),
      gap(10.0, 60.0), len(2.7, 54.0), unit01(0.0, 1.0);
  QuadratureAgreement agree;
  int tensor = 0, tried = 0, near_threshold = 0;
  for (int k = 0; k < 8000; ++k) {
    const bool edge = k % 2 == 1;  // 54 nm pairs at 1-1.6 times the rule's closest distance
    const double th = ang(rng), la = edge ? 54.0 : len(rng), lb = edge || k % 3 != 0 ? la : len(rng);
    const double phi = 2.0 * M_PI * unit01(rng);
    const Vec3 a = la * X, b = lb * Vec3{std::cos(th), std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi)};
    const double g = edge ? kTensorRuleDistanceRatio * la * (1.0 + 0.6 * unit01(rng)) : gap(rng);
    const Vec3 P = edge ? Vec3{0.8 * off(rng), g * std::cos(phi + 1.0), g * std::sin(phi + 1.0)}
                        : Vec3{off(rng), gap(rng) * std::cos(phi + 1.0), gap(rng) * std::sin(phi + 1.0)};
    const double d = segment_distance(P, a, Vec3{0, 0, 0}, b);
    if (d < kTensorRuleDistanceRatio * std::max(la, lb) || d > 60.0) continue;
    ++tried;
    const CylinderPairIntegral c = cylinder_pair_integral(P, a, b, true);
    const CylinderPairIntegral e = cylinder_pair_integral(P, a, b, false);
    ASSERT_EQ(c.I, e.I) << k;
    if (c.closed_form) continue;
    EXPECT_GT(c.tensor_nodes, 0) << "pair " << k << " went to the adaptive quadrature";
    ++tensor;
    if (d < 0.5 * std::max(la, lb)) ++near_threshold;
    agree.check(P, a, b, c, k);
  }
  EXPECT_GT(tensor, 1000) << tensor << " of " << tried;
  EXPECT_GT(near_threshold, 300);
  EXPECT_LT(agree.worst, 1e-12);
  agree.record();
  std::printf("tensor rule: %d of %d distant pairs (%d closer than half the length), worst relative difference %.3e\n",
              tensor, tried, near_threshold, agree.worst);
}

TEST(CylinderPairIntegral, TensorRuleMatchesIndependentQuadrature) {
  // Parallel and near-parallel pairs at the rule's closest distance (3/8 of the longer length)
  // and beyond, against the long-double nested quadrature of the test support.
  const double L = 54.0;
  int used = 0;
  for (const double d : {kTensorRuleDistanceRatio * L, 27.0, 30.0, 40.0, 50.0})
    for (const double stagger : {0.0, 13.5, 27.0, 54.0, -40.0})
      for (const double th : {0.0, 1e-4, 0.02}) {
        const Geometry g{"bundle", {0, 0, 0}, L * X, {stagger, d, 0}, L * Vec3{std::cos(th), 0, std::sin(th)}};
        const CylinderPairIntegral c = cylinder_pair_integral(g.ri - g.rj, g.ai, g.bj, true);
        if (c.tensor_nodes > 0) ++used;
        const double ref = ref_I(g);
        EXPECT_NEAR(c.I, ref, 1e-12 * ref) << "d " << d << " stagger " << stagger << " angle " << th;
      }
  EXPECT_GT(used, 20);
}

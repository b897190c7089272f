#pragma once
// The excluded-volume double integral of two straight cylinders and its derivatives.
//
//   I = int_0^1 int_0^1 ds dt / |P + s a - t b|^4
//
// with cylinder i from r_i to r_i + a, cylinder j from r_j to r_j + b, P = r_i - r_j.
//
// Three methods. (1) Closed form: the divergence theorem on the parameter square reduces I
// and the moments below to point-to-segment integrals along its four edges (derivation in
// cylinder_pair_integral.cpp and docs/model.md). It divides by the squared distance of the
// two infinite lines and by |a x b|^2; where the lines nearly meet outside the cylinders,
// the same integrals written with the in-plane part of the distance take over. Either is
// used only when the cancellation it suffers, bounded for each pair by a running error
// bound, keeps its relative error near 1e-11 (the tolerance of the quadrature).
// (2) Otherwise, for cylinders at least 3/8 of the longer one's length apart (the
// near-parallel pairs of bundles): a tensor Gauss-Legendre rule whose node counts follow
// from the distance (the integrand's singularities bound its convergence, a-priori; see
// tensor_rule() in cylinder_pair_integral.cpp).
// (3) Otherwise (close near-parallel, collinear, ...) the certified quadrature:
// the inner integral over s is done in closed form, written in an angle variable so
// that it stays accurate for parallel, collinear and near-collinear geometries (no 1/Delta
// cancellation), or by 16-point Gauss-Legendre when the point r_j(t) is at least one
// cylinder lengths from cylinder i (then that rule is accurate to round-off). The outer
// integral over t is globally adaptive Gauss-Kronrod 10-21, bisecting until the
// |K21 - G10| estimate of every integral is below kRelTol of its value.
//
// For forces every method gives the gradient of I with respect to P, a and b through the
// moments M_mn = int int s^m t^n Q^-3, Q = |...|^2, m + n <= 2 (dQ^-2 = -2 Q^-3 dQ).
#include "sim/core/vec3.hpp"

namespace cytoquake::sim {

struct CylinderPairIntegral {
  double I = 0.0;  ///< int int Q^-2, nm^-4
  /// Gradient of I with respect to P, a and b (nm^-5); filled only when requested.
  Vec3 dP, da, db;
  /// Moments M_mn of Q^-3 (nm^-6): filled by the quadrature only (the closed form computes
  /// them about the lines' closest points, see cylinder_pair_integral.cpp).
  double m00 = 0.0, m10 = 0.0, m01 = 0.0, m20 = 0.0, m11 = 0.0, m02 = 0.0;
  int panels = 0;            ///< t-subintervals used by the adaptive rule (diagnostic)
  int tensor_nodes = 0;      ///< nodes of the tensor Gauss rule, when it was used (diagnostic)
  bool closed_form = false;  ///< true when the closed form was used (diagnostic)
};

/// Relative accuracy the adaptive outer rule is driven to, for I and for every moment.
inline constexpr double kCylinderPairRelTol = 1e-11;
/// The tensor rule takes the pairs the closed form refuses whose segment distance is at least
/// this fraction of the longer cylinder's length (and the quadrature the closer ones).
inline constexpr double kTensorRuleDistanceRatio = 0.375;

/// I alone (with_moments = false: the gradient is left zero) or I and its gradient; I is the
/// same number either way. Returns +inf in I when the cylinders intersect.
CylinderPairIntegral cylinder_pair_integral(const Vec3& P, const Vec3& a, const Vec3& b, bool with_moments);

/// The same by the certified adaptive quadrature alone (the fallback of the closed form;
/// exposed so that tests can compare the two methods).
CylinderPairIntegral cylinder_pair_integral_quadrature(const Vec3& P, const Vec3& a, const Vec3& b, bool with_moments);

}  // namespace cytoquake::sim

#pragma once
// Building blocks of ForceTerm::element_curvature: positive semi-definite approximations of
// element Hessians (pN/nm), dense and row-major over the element's bead coordinates.
#include <algorithm>
#include <array>
#include <cstddef>
#include <span>

#include "sim/core/vec3.hpp"

namespace cytoquake::sim {

/// Symmetric 3 x 3 block, row-major.
using Mat3 = std::array<double, 9>;

/// The PSD part of the Hessian of 1/2 k (|d| - l0)^2 with respect to d:
///   k n n^T + k max(0, 1 - l0/|d|) (I - n n^T),  n = d / |d|.
/// The first term is the axial stiffness; the second is the transverse stiffness of the
/// tension k (|d| - l0) / |d|, negative under compression, where it is dropped so that the
/// result stays PSD. At |d| = 0 (direction undefined) the isotropic k I.
inline Mat3 spring_curvature(const Vec3& d, double k, double l0) {
  const double l = norm(d);
  Mat3 a{};
  if (!(l > 0.0)) {
    a[0] = a[4] = a[8] = k;
    return a;
  }
  const Vec3 n = (1.0 / l) * d;
  const double transverse = k * std::max(0.0, 1.0 - l0 / l);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[3 * i + j] = (k - transverse) * n[i] * n[j] + (i == j ? transverse : 0.0);
  return a;
}

/// Projector onto the plane normal to d, divided by |d|: the Jacobian of d / |d|. Zero at d = 0.
inline Mat3 unit_vector_jacobian(const Vec3& d) {
  const double l = norm(d);
  Mat3 p{};
  if (!(l > 0.0)) return p;
  const Vec3 n = (1.0 / l) * d;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p[3 * i + j] = ((i == j ? 1.0 : 0.0) - n[i] * n[j]) / l;
  return p;
}

/// h (3m x 3m, m = w.size()) = (w w^T) (x) a: the curvature of a term that depends on the
/// beads only through the combination sum_m w_m r_m (a spring between interpolated sites).
inline void weighted_outer(std::span<const double> w, const Mat3& a, std::span<double> h) {
  const std::size_t m = w.size(), dim = 3 * m;
  for (std::size_t p = 0; p < m; ++p)
    for (std::size_t q = 0; q < m; ++q)
      for (std::size_t i = 0; i < 3; ++i)
        for (std::size_t j = 0; j < 3; ++j) h[(3 * p + i) * dim + 3 * q + j] = w[p] * w[q] * a[3 * i + j];
}

}  // namespace cytoquake::sim

#pragma once
// Filament bending, one element per pair of adjacent cylinders of a filament:
//   U = eps (1 - cos theta),  cos theta = a.b / (|a||b|),  a = r1 - r0, b = r2 - r1,
// theta the angle between the two cylinders (0 for a straight filament). eps (pN nm) is
// per cylinder pair and is NOT rescaled by the rest length.
#include <cstdint>
#include <vector>

#include "sim/mechanics/force_term.hpp"
#include "sim/core/network.hpp"
#include "sim/mechanics/terms/curvature.hpp"
#include "sim/core/vec3.hpp"

namespace cytoquake::sim {

class FilamentBending final : public ElementwiseTerm<FilamentBending> {
 public:
  FilamentBending(const Network& net, const MechanicsParams& p);

  std::string_view name() const override { return "bending"; }
  std::size_t num_elements() const override { return eps_ == 0.0 ? 0 : hinge_.size(); }
  ElementBeads element_beads(std::size_t e) const override {
    const auto b = hinge_[e].b0;
    return {{b, b + 1, b + 2}, 3};
  }
  std::string describe_element(std::size_t e) const override;

  /// Gauss-Newton: U = eps/2 |v|^2 exactly, v = b/|b| - a/|a| (|v|^2 = 2 - 2 cos theta), so
  /// eps J^T J, J = dv/d(r0, r1, r2) = (P_a, -P_a - P_b, P_b), P the unit-vector Jacobians:
  /// PSD, and the exact Hessian up to the eps v . d2v term, O(theta).
  bool element_curvature(std::span<const double> x, std::size_t e, std::span<double> h) const override {
    const std::uint32_t b0 = hinge_[e].b0;
    const Vec3 r0 = bead(x, b0), r1 = bead(x, b0 + 1), r2 = bead(x, b0 + 2);
    const Mat3 pa = unit_vector_jacobian(r1 - r0), pb = unit_vector_jacobian(r2 - r1);
    std::array<Mat3, 3> j{};
    for (int k = 0; k < 9; ++k) {
      j[0][k] = pa[k];
      j[1][k] = -pa[k] - pb[k];
      j[2][k] = pb[k];
    }
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q)
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            double s = 0.0;  // (J_p^T J_q)_rc; the blocks are symmetric
            for (int m = 0; m < 3; ++m) s += j[p][3 * m + r] * j[q][3 * m + c];
            h[(3 * p + r) * 9 + 3 * q + c] = eps_ * s;
          }
    return true;
  }

  template <bool kForces>
  double eval(std::span<const double> x, std::size_t e, std::span<double> f) const {
    const std::uint32_t b0 = hinge_[e].b0;
    const Vec3 r0 = bead(x, b0), r1 = bead(x, b0 + 1), r2 = bead(x, b0 + 2);
    const Vec3 a = r1 - r0, b = r2 - r1;
    const double la2 = norm2(a), lb2 = norm2(b);
    const double inv_ab = 1.0 / std::sqrt(la2 * lb2);
    const double c = dot(a, b) * inv_ab;
    if constexpr (kForces) {
      // dcos/da = b/(|a||b|) - cos a/|a|^2 ;  dcos/db = a/(|a||b|) - cos b/|b|^2
      const Vec3 dca = inv_ab * b - (c / la2) * a;
      const Vec3 dcb = inv_ab * a - (c / lb2) * b;
      // U = eps(1 - c): F0 = -dU/dr0 = -eps dc/da, F2 = +eps dc/db, F1 = -(F0 + F2).
      const Vec3 f0 = -eps_ * dca;
      const Vec3 f2 = eps_ * dcb;
      add_to_bead(f, b0, f0);
      add_to_bead(f, b0 + 1, -(f0 + f2));
      add_to_bead(f, b0 + 2, f2);
    }
    return eps_ * (1.0 - c);
  }

 private:
  struct Hinge {
    std::uint32_t b0;                  ///< beads b0, b0+1, b0+2
    std::uint32_t filament, cylinder;  ///< cylinders `cylinder` and `cylinder + 1`
  };
  double eps_;
  std::vector<Hinge> hinge_;
};

}  // namespace cytoquake::sim

#pragma once
// Boundary repulsion of a hard-walled box [0, L]^3, one element per bead:
//   U = eps_b sum over the six walls of exp(-d / lambda),
// d the bead's (signed) distance to that wall: x, L_x - x, y, L_y - y, z, L_z - z.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "sim/mechanics/force_term.hpp"
#include "sim/core/network.hpp"
#include "sim/core/vec3.hpp"

namespace cytoquake::sim {

class BoundaryRepulsion final : public ElementwiseTerm<BoundaryRepulsion> {
 public:
  BoundaryRepulsion(const Network& net, const MechanicsParams& p);

  std::string_view name() const override { return "boundary"; }
  std::size_t num_elements() const override { return eps_ == 0.0 ? 0 : nbeads_; }
  ElementBeads element_beads(std::size_t e) const override { return {{static_cast<std::uint32_t>(e)}, 1}; }
  std::string describe_element(std::size_t e) const override;

  /// The exact Hessian (diagonal, positive: each wall's energy is convex).
  bool element_curvature(std::span<const double> x, std::size_t e, std::span<double> h) const override {
    std::fill(h.begin(), h.begin() + 9, 0.0);
    for (int d = 0; d < 3; ++d) {
      const double xd = x[3 * e + d];
      h[4 * d] = eps_ * inv_lambda_ * inv_lambda_ * (std::exp(-xd * inv_lambda_) + std::exp(-(box_[d] - xd) * inv_lambda_));
    }
    return true;
  }

  template <bool kForces>
  double eval(std::span<const double> x, std::size_t e, std::span<double> f) const {
    double u = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double xd = x[3 * e + d];
      const double lo = std::exp(-xd * inv_lambda_);
      const double hi = std::exp(-(box_[d] - xd) * inv_lambda_);
      u += lo + hi;
      if constexpr (kForces) f[3 * e + d] += eps_ * inv_lambda_ * (lo - hi);
    }
    return eps_ * u;
  }

 private:
  double eps_, inv_lambda_;
  std::array<double, 3> box_;
  std::size_t nbeads_;
  std::vector<std::uint32_t> filament_, local_;  ///< for messages
};

}  // namespace cytoquake::sim

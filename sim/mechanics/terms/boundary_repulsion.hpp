#pragma once
// Boundary repulsion of a hard-walled box [0, L]^3, one element per bead:
//   U = eps_b sum over the six walls of exp(-d / lambda),
// d the bead's (signed) distance to that wall: x, L_x - x, y, L_y - y, z, L_z - z.
// A wall farther than kBoundaryRange screening lengths is left out: its share is below
// e^-40 eps_b (4e-18 eps_b; 1.7e-16 pN nm and 6e-17 pN at the defaults), far below the
// rounding of any energy or force it would be added to, and a contracted network is hundreds
// of nanometres from every wall, where the exponentials were most of an evaluation's cost
// outside the excluded volume.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "sim/mechanics/force_term.hpp"
#include "sim/core/network.hpp"
#include "sim/core/vec3.hpp"

namespace cytoquake::sim {

/// Walls farther than this many screening lengths are left out (see above).
inline constexpr double kBoundaryRange = 40.0;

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
      const auto [lo, hi] = walls(x[3 * e + d], d);
      h[4 * d] = eps_ * inv_lambda_ * inv_lambda_ * (lo + hi);
    }
    return true;
  }

  template <bool kForces>
  double eval(std::span<const double> x, std::size_t e, std::span<double> f) const {
    double u = 0.0;
    for (int d = 0; d < 3; ++d) {
      const auto [lo, hi] = walls(x[3 * e + d], d);
      u += lo + hi;
      if constexpr (kForces) f[3 * e + d] += eps_ * inv_lambda_ * (lo - hi);
    }
    return eps_ * u;
  }

 private:
  // exp(-d / lambda) of the lower and the upper wall of dimension d at coordinate xd, 0
  // beyond kBoundaryRange screening lengths.
  std::pair<double, double> walls(double xd, int d) const {
    const double s_lo = xd * inv_lambda_, s_hi = (box_[d] - xd) * inv_lambda_;
    return {s_lo > kBoundaryRange ? 0.0 : std::exp(-s_lo), s_hi > kBoundaryRange ? 0.0 : std::exp(-s_hi)};
  }

  double eps_, inv_lambda_;
  std::array<double, 3> box_;
  std::size_t nbeads_;
  std::vector<std::uint32_t> filament_, local_;  ///< for messages
};

}  // namespace cytoquake::sim

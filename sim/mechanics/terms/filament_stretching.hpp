#pragma once
// Filament stretching, one element per cylinder:  U = 1/2 K (l - l0)^2,
// l = |r_{c+1} - r_c|, l0 = cylinder_rest_length (monomers * monomer_length). K (pN/nm) is per cylinder and is
// NOT rescaled by the rest length (MEDYAN multiplies it by 54 nm / l0; we do not).
#include <cstdint>
#include <vector>

#include "sim/mechanics/force_term.hpp"
#include "sim/core/network.hpp"
#include "sim/mechanics/terms/curvature.hpp"
#include "sim/core/vec3.hpp"

namespace cytoquake::sim {

class FilamentStretching final : public ElementwiseTerm<FilamentStretching> {
 public:
  FilamentStretching(const Network& net, const MechanicsParams& p);

  std::string_view name() const override { return "stretching"; }
  std::size_t num_elements() const override { return k_ == 0.0 ? 0 : cyl_.size(); }
  ElementBeads element_beads(std::size_t e) const override { return {{cyl_[e].b0, cyl_[e].b0 + 1}, 2}; }
  std::string describe_element(std::size_t e) const override;

  /// curvature.hpp's spring_curvature, the tension's transverse stiffness dropped under compression.
  bool element_curvature(std::span<const double> x, std::size_t e, std::span<double> h) const override {
    const Cyl& c = cyl_[e];
    static constexpr std::array<double, 2> w{-1.0, 1.0};
    weighted_outer(w, spring_curvature(bead(x, c.b0 + 1) - bead(x, c.b0), k_, c.l0), h);
    return true;
  }

  template <bool kForces>
  double eval(std::span<const double> x, std::size_t e, std::span<double> f) const {
    const Cyl& c = cyl_[e];
    const Vec3 d = bead(x, c.b0 + 1) - bead(x, c.b0);
    const double l = norm(d);
    const double dl = l - c.l0;
    if constexpr (kForces) {
      // At l = 0 the direction is undefined; the energy is still finite, the force is taken as 0.
      if (l > 0.0) {
        const Vec3 g = (k_ * dl / l) * d;  // dU/dr_{c+1}
        add_to_bead(f, c.b0, g);
        add_to_bead(f, c.b0 + 1, -g);
      }
    }
    return 0.5 * k_ * dl * dl;
  }

 private:
  struct Cyl {
    std::uint32_t b0;  ///< first bead; the second is b0 + 1
    std::uint32_t filament, cylinder;
    double l0;
  };
  double k_;
  std::vector<Cyl> cyl_;
};

}  // namespace cytoquake::sim

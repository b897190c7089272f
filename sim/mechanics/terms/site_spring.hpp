#pragma once
// A harmonic spring between two binding sites, the common element of the linker and motor
// terms:  U = 1/2 k (l - l0)^2,  l = |p_a - p_b|,  p = (1 - s) r_c + s r_{c+1}.
// The force on a site is shared by its cylinder's two beads in the ratio (1 - s) : s.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/mechanics/force_term.hpp"
#include "sim/core/network.hpp"
#include "sim/mechanics/terms/curvature.hpp"
#include "sim/core/vec3.hpp"

namespace cytoquake::sim {

class SiteSpringTerm : public ElementwiseTerm<SiteSpringTerm> {
 public:
  struct Spring {
    std::uint32_t a0, b0;  ///< first bead of each site's cylinder (the second is +1)
    double sa, sb;         ///< site positions in [0, 1]
    double l0;             ///< nm
    double k;              ///< pN/nm
  };

  std::size_t num_elements() const override { return springs_.size(); }
  ElementBeads element_beads(std::size_t e) const override {
    const Spring& s = springs_[e];
    return {{s.a0, s.a0 + 1, s.b0, s.b0 + 1}, 4};
  }
  std::string describe_element(std::size_t e) const override { return label_ + " " + std::to_string(index_[e]); }

  /// curvature.hpp's spring_curvature of the site separation, shared by the beads with the
  /// interpolation weights (exact where the spring is stretched: the sites are linear in x).
  bool element_curvature(std::span<const double> x, std::size_t e, std::span<double> h) const override {
    const Spring& s = springs_[e];
    const std::array<double, 4> w{1.0 - s.sa, s.sa, s.sb - 1.0, -s.sb};
    weighted_outer(w, spring_curvature(site(x, s.a0, s.sa) - site(x, s.b0, s.sb), s.k, s.l0), h);
    return true;
  }

  template <bool kForces>
  double eval(std::span<const double> x, std::size_t e, std::span<double> f) const {
    const Spring& s = springs_[e];
    const Vec3 d = site(x, s.a0, s.sa) - site(x, s.b0, s.sb);
    const double l = norm(d);
    const double dl = l - s.l0;
    if constexpr (kForces) {
      if (l > 0.0) {                          // at l = 0 the direction is undefined; the force is taken as 0
        const Vec3 fa = (-s.k * dl / l) * d;  // force on site a; site b gets -fa
        add_to_bead(f, s.a0, (1.0 - s.sa) * fa);
        add_to_bead(f, s.a0 + 1, s.sa * fa);
        add_to_bead(f, s.b0, (s.sb - 1.0) * fa);
        add_to_bead(f, s.b0 + 1, -s.sb * fa);
      }
    }
    return 0.5 * s.k * dl * dl;
  }

 protected:
  explicit SiteSpringTerm(std::string label) : label_(std::move(label)) {}
  /// Adds a spring for element `index` of the network's linker or motor list; k = 0 skips it.
  void add(const std::vector<std::size_t>& offsets, std::size_t index, const BindingSite& a, const BindingSite& b,
           double l0, double k) {
    if (k == 0.0) return;
    springs_.push_back({static_cast<std::uint32_t>(offsets[a.filament] + a.cylinder),
                        static_cast<std::uint32_t>(offsets[b.filament] + b.cylinder), a.position, b.position, l0, k});
    index_.push_back(static_cast<std::uint32_t>(index));
  }

 private:
  static Vec3 site(std::span<const double> x, std::uint32_t b0, double s) {
    return (1.0 - s) * bead(x, b0) + s * bead(x, b0 + 1);
  }
  std::string label_;
  std::vector<Spring> springs_;
  std::vector<std::uint32_t> index_;  ///< position in the network's linker/motor list
};

}  // namespace cytoquake::sim

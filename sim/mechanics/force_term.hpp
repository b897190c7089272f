#pragma once
// The interface every mechanical energy term implements (cf. LAMMPS force styles).
//
// A term is a sum over elements (a cylinder, a pair of adjacent cylinders, a linker, a
// motor, an interacting cylinder pair, a bead against the walls). Each element couples at
// most four beads and can be evaluated on its own: the stability module uses that to
// re-evaluate only the elements touched by a displaced bead, and the tests use it to check
// one-element against bulk evaluation.
//
// Conventions: x is the flat coordinate array x0 y0 z0 x1 ... (nm); forces are -dU/dx (pN)
// and are *accumulated* into f with +=; energies are pN nm.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace cytoquake::sim {

/// The beads one element couples (global bead indices; at most four).
struct ElementBeads {
  std::array<std::uint32_t, 4> index{};
  std::uint32_t count = 0;
  std::span<const std::uint32_t> beads() const& { return {index.data(), count}; }
  // A span into a temporary would dangle (e.g. `for (auto b : t.element_beads(e).beads())`).
  std::span<const std::uint32_t> beads() const&& = delete;
};

class ForceTerm {
 public:
  virtual ~ForceTerm() = default;

  /// Short name, used as the key of the per-term energy report ("stretching", ...).
  virtual std::string_view name() const = 0;

  /// Refreshes configuration-dependent element lists (neighbour pairs) at x. ForceField
  /// calls it before every evaluation so that the energy is a function of x alone; a
  /// caller that needs a fixed element set (finite differences) calls it once and then
  /// evaluates at displaced positions without it. Terms with a fixed topology ignore it.
  virtual void update(std::span<const double> x) { (void)x; }

  virtual std::size_t num_elements() const = 0;
  virtual ElementBeads element_beads(std::size_t e) const = 0;
  /// Human-readable identity of element e, e.g. "filament 3, cylinder 4".
  virtual std::string describe_element(std::size_t e) const = 0;

  /// Energy of element e alone.
  virtual double element_energy(std::span<const double> x, std::size_t e) const = 0;
  /// f += forces of element e; returns its energy.
  virtual double add_element_forces(std::span<const double> x, std::size_t e, std::span<double> f) const = 0;

  /// A positive semi-definite approximation of element e's Hessian (pN/nm), for the
  /// minimiser's preconditioner: written into h (overwritten), (3k)^2 entries row-major,
  /// k = element_beads(e).count, coordinates in element_beads order. Returns false when the
  /// term provides none (the default); such a term is left out of the preconditioner.
  virtual bool element_curvature(std::span<const double> x, std::size_t e, std::span<double> h) const {
    (void)x;
    (void)e;
    (void)h;
    return false;
  }

  /// Energy summed over all current elements.
  virtual double energy(std::span<const double> x) const = 0;
  /// f += forces of all current elements; returns the term's energy.
  virtual double add_forces(std::span<const double> x, std::span<double> f) const = 0;
};

/// Implements the per-element and bulk entry points from one inlined kernel
/// `template <bool kForces> double eval(x, e, f) const` of the derived class, so that the
/// bulk loop pays no virtual call per element and both paths share one formula.
template <class Derived>
class ElementwiseTerm : public ForceTerm {
 public:
  double element_energy(std::span<const double> x, std::size_t e) const final {
    return self().template eval<false>(x, e, {});
  }
  double add_element_forces(std::span<const double> x, std::size_t e, std::span<double> f) const final {
    return self().template eval<true>(x, e, f);
  }
  double energy(std::span<const double> x) const final {
    double u = 0.0;
    const std::size_t n = self().num_elements();
    for (std::size_t e = 0; e < n; ++e) u += self().template eval<false>(x, e, {});
    return u;
  }
  double add_forces(std::span<const double> x, std::span<double> f) const final {
    double u = 0.0;
    const std::size_t n = self().num_elements();
    for (std::size_t e = 0; e < n; ++e) u += self().template eval<true>(x, e, f);
    return u;
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace cytoquake::sim

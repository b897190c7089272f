#pragma once
// The mechanical energy of a network as a sum of force terms.
//
// The force field is what the minimiser and the stability module see: positions in
// (flat x0 y0 z0 x1 ..., nm), energy (pN nm) and forces (pN) out, plus the terms with the
// beads each element couples. It is built from a Network's topology and the parameters;
// positions are passed to every call, so one ForceField serves any configuration of the
// same topology. It sums terms and nothing else: how its energy is minimised is
// sim/minimize/energy_minimizer.hpp.
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/core/mechanics_params.hpp"
#include "sim/core/network.hpp"
#include "sim/mechanics/force_term.hpp"

namespace cytoquake::sim {

class ExcludedVolume;
class BoundaryRepulsion;

/// A term produced a NaN or an infinite energy; the message names term and element.
class NonFiniteEnergy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TermEnergy {
  std::string name;
  double energy;  ///< pN nm
};

class ForceField {
 public:
  ForceField(const Network& net, const MechanicsParams& params);

  std::size_t num_beads() const { return num_beads_; }
  /// The filament of every bead (its index in the network).
  std::span<const std::uint32_t> bead_filaments() const { return bead_filament_; }
  std::size_t num_dofs() const { return 3 * num_beads_; }
  const MechanicsParams& params() const { return params_; }
  std::span<const std::unique_ptr<ForceTerm>> terms() const { return terms_; }
  /// The excluded-volume and boundary terms among terms() (the minimiser's far-pair model
  /// and the chemistry's end loads need them by kind).
  const ExcludedVolume& excluded_volume() const { return *excluded_volume_; }
  const BoundaryRepulsion& boundary() const { return *boundary_; }

  /// Refreshes every term's element lists at x (called by the evaluations below).
  void update(std::span<const double> x);
  /// Takes over other's neighbour lists where they describe the same elements (a force field
  /// of the same network one simulation cycle earlier): saves their rebuild, changes no
  /// energy. Returns true if it took any.
  bool adopt_neighbor_lists(const ForceField& other);

  /// Total energy at x. Throws NonFiniteEnergy.
  double energy(std::span<const double> x);
  /// Total energy at x; f is overwritten with the forces -dU/dx. Throws NonFiniteEnergy.
  double energy_and_forces(std::span<const double> x, std::span<double> f);
  /// Energy of each term, in the order of terms(). Throws NonFiniteEnergy. At the
  /// configuration of the last energy_and_forces call (bit for bit) the energies it
  /// computed are reused: every term's energy is the same number with and without forces,
  /// so the result does not depend on that.
  std::vector<TermEnergy> energy_by_term(std::span<const double> x);

 private:
  [[noreturn]] void report_non_finite(const ForceTerm& t, std::span<const double> x) const;
  void check_size(std::span<const double> x) const;

  MechanicsParams params_;
  std::size_t num_beads_;
  std::vector<std::uint32_t> bead_filament_;
  std::vector<std::unique_ptr<ForceTerm>> terms_;
  ExcludedVolume* excluded_volume_ = nullptr;  ///< owned by terms_
  BoundaryRepulsion* boundary_ = nullptr;      ///< owned by terms_
  std::vector<double> last_x_;      ///< configuration of the last energy_and_forces, nm
  std::vector<double> last_terms_;  ///< its energy per term, pN nm
};

}  // namespace cytoquake::sim

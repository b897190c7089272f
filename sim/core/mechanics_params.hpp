#pragma once
// Parameters of the mechanical model ([mechanics] section of a condition file). Field names
// equal the config keys. Units: nm, pN; energies pN nm. Defaults are Table S1 of the
// reference study. A force constant of 0 disables its term.
#include <cstdint>
#include <span>

#include "sim/core/param_spec.hpp"

namespace cytoquake::sim {

/// Thermal energy at the reference study's temperature, pN nm.
inline constexpr double kDefaultKT = 4.1;

struct MechanicsParams {
  double filament_stretching_k = 100.0;  ///< pN/nm, per cylinder (not scaled by rest length)
  double filament_bending_eps = 1344.0;  ///< pN nm, per pair of adjacent cylinders
  double linker_stretching_k = 8.0;      ///< pN/nm, alpha-actinin
  double motor_head_stretching_k = 2.5;  ///< pN/nm per bound NMIIA head
  double excluded_volume_k = 1.0e5;      ///< pN nm^5 (s, t dimensionless in the double integral)
  double excluded_volume_cutoff =
      50.0;                    ///< nm, minimum segment-segment distance below which a pair interacts (docs/model.md)
  double boundary_eps = 41.0;  ///< pN nm, per bead per wall
  double boundary_screening_length = 2.7;  ///< nm
  double monomer_length = 2.7;             ///< nm per actin monomer
  std::int64_t cylinder_monomers = 20;     ///< monomers in a full cylinder
  double kT = kDefaultKT;                  ///< pN nm

  static std::span<const ParamField<MechanicsParams>> fields();
  /// Throws ParamError naming the first out-of-range field.
  void validate() const { validate_fields<MechanicsParams>(*this, "mechanics", fields()); }
};

/// Values computed once from MechanicsParams, kept apart from the user-facing fields.
struct MechanicsDerived {
  double full_cylinder_length;  ///< nm, monomer_length * cylinder_monomers

  explicit MechanicsDerived(const MechanicsParams& p)
      : full_cylinder_length(p.monomer_length * static_cast<double>(p.cylinder_monomers)) {}
};

}  // namespace cytoquake::sim

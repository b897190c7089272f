#pragma once
// Parameter structs of the mechanical model and the minimiser. Field names equal the
// config keys of the [mechanics] and [minimizer] sections. Units: nm, pN, s; energies pN nm.
// Defaults are Table S1 of the reference study. A force constant of 0 disables its term.
#include <cstdint>
#include <span>

#include "sim/param_spec.hpp"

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

struct MinimizerParams {
  double force_tolerance = 1.0;           ///< pN; stop when max bead |F| <= this
  std::int64_t max_iterations = 100000;   ///< conjugate-gradient iterations (line searches)
  double max_initial_displacement = 1.0;  ///< nm; largest bead move of a line search's first trial step
  /// CG iterations between rebuilds of the curvature preconditioner at the current point;
  /// 0 = no preconditioner (plain Polak-Ribiere+ CG)
  std::int64_t preconditioner_refresh = 8;
  /// 1: the preconditioner holds the couplings that linker and motor springs make between
  /// their two filaments; 0: each filament sees its ends of the springs as anchored to fixed
  /// points (a matrix block-diagonal by filament: a factorisation without cross-link fill)
  std::int64_t preconditioner_cross_links = 0;
  /// nm; excluded-volume pairs farther apart than this (segment distance) where a
  /// linearisation starts are taken to first order about that point, and the model is
  /// re-linearised until the exact forces meet the tolerance; 0 = every pair exact in every
  /// evaluation (docs/model.md, Minimiser)
  double far_pair_distance = 11.0;
  /// nm; under a linearisation no far pair may come closer than this (trial points that
  /// could bring one closer are rejected; a step that uses half of that room re-linearises);
  /// below far_pair_distance
  double far_pair_min_distance = 5.0;

  static std::span<const ParamField<MinimizerParams>> fields();
  void validate() const;
};

}  // namespace cytoquake::sim

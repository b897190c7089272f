#pragma once
// Parameters of the chemistry ([chemistry] section of a condition file). Field names equal
// the config keys. Units: nm, pN, s, concentrations in uM, bimolecular rates in uM^-1 s^-1,
// diffusion coefficients in um^2/s. Defaults: Table S1 of the reference study and issue 3.
#include <cstdint>
#include <span>

#include "sim/core/param_spec.hpp"

namespace cytoquake::sim {

/// Avogadro's number, 1/mol.
inline constexpr double kAvogadro = 6.02214076e23;
/// Litres per nm^3.
inline constexpr double kLitresPerNm3 = 1e-24;
/// Moles per micromole.
inline constexpr double kMolPerMicromole = 1e-6;

struct ChemistryParams {
  double compartment_size = 500.0;      ///< nm, cubic compartment side
  double actin_concentration = 13.3;    ///< uM, initial free G-actin
  double linker_concentration = 2.82;   ///< uM, alpha-actinin (condition level 3)
  double motor_concentration = 0.04;    ///< uM, NMIIA minifilaments (condition level 3)
  double actin_diffusion = 20.0;        ///< um^2/s
  double linker_diffusion = 2.0;        ///< um^2/s
  double motor_diffusion = 0.2;         ///< um^2/s
  double polymerization_plus = 11.6;    ///< uM^-1 s^-1
  double polymerization_minus = 1.3;    ///< uM^-1 s^-1
  double depolymerization_plus = 1.4;   ///< s^-1
  double depolymerization_minus = 0.8;  ///< s^-1
  double ratchet_force = 1.5;           ///< pN, Brownian-ratchet F0
  std::int64_t linker_sites_per_cylinder = 4;
  double linker_binding = 0.7;        ///< uM^-1 s^-1
  double linker_unbinding = 0.3;      ///< s^-1 at zero force
  double linker_slip_force = 17.2;    ///< pN, slip-bond F0
  double linker_min_distance = 30.0;  ///< nm, binding window
  double linker_max_distance = 40.0;  ///< nm
  std::int64_t motor_sites_per_cylinder = 8;
  std::int64_t motor_heads_min = 15;  ///< N_total drawn uniformly in [min, max]
  std::int64_t motor_heads_max = 25;
  double motor_head_binding = 0.2;          ///< s^-1, k_head,bind
  double motor_head_unbinding = 1.7;        ///< s^-1, k0_head,unbind
  double motor_beta = 2.0;                  ///< pN^-1 scale of N_bound(F) = rho N + beta F / N
  double motor_step = 6.0;                  ///< nm, d_step
  double motor_stall_force = 100.0;         ///< pN
  double motor_alpha = 0.2;                 ///< Hill-type stall parameter
  double motor_catch_force = 12.6;          ///< pN, F0 of the catch bond per head
  double motor_min_unbinding_factor = 0.1;  ///< floor of the catch-bond factor
  double motor_min_distance = 175.0;        ///< nm, binding window
  double motor_max_distance = 225.0;        ///< nm

  static std::span<const ParamField<ChemistryParams>> fields();
  /// Ranges of every field, plus min <= max for the windows and head counts.
  void validate() const;
};

/// Copies of a species per uM in a cubic compartment of side `side_nm` (75.28 for 500 nm).
inline double copies_per_micromolar(double side_nm) {
  return kMolPerMicromole * kAvogadro * side_nm * side_nm * side_nm * kLitresPerNm3;
}

}  // namespace cytoquake::sim

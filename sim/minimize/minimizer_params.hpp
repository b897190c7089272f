#pragma once
// Parameters of the energy minimisation ([minimizer] section of a condition file). Field
// names equal the config keys. Units: nm, pN.
#include <cstdint>
#include <span>

#include "sim/core/param_spec.hpp"

namespace cytoquake::sim {

struct MinimizerParams {
  double force_tolerance = 1.0;           ///< pN; stop when max bead |F| <= this
  std::int64_t max_iterations = 100000;   ///< conjugate-gradient iterations (line searches)
  double max_initial_displacement = 4.0;  ///< nm; largest bead move of a line search's first trial step
  /// CG iterations between rebuilds of the curvature preconditioner at the current point;
  /// 0 = no preconditioner (plain Polak-Ribiere+ CG)
  std::int64_t preconditioner_refresh = 8;
  /// true: the preconditioner holds the couplings that linker and motor springs make
  /// between their two filaments; false: each filament sees its ends of the springs as
  /// anchored to fixed points (a matrix block-diagonal by filament: a factorisation without
  /// cross-link fill)
  bool preconditioner_cross_links = false;
  /// nm; excluded-volume pairs farther apart than this (segment distance) where a
  /// linearisation starts are taken to first order about that point, and the model is
  /// re-linearised until the exact forces meet the tolerance; 0 = every pair exact in every
  /// evaluation (docs/model.md, Minimiser)
  double far_pair_distance = 7.0;
  /// nm; under a linearisation no far pair may come closer than this (trial points that
  /// could bring one closer are rejected; a step that uses half of that room re-linearises);
  /// below far_pair_distance
  double far_pair_min_distance = 4.0;

  static std::span<const ParamField<MinimizerParams>> fields();
  void validate() const;
};

}  // namespace cytoquake::sim

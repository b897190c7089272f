#pragma once
// Normal modes of a Hessian: the full spectrum, solved block by block over the connected
// components of the bead interaction graph (H is block diagonal over them), merged in
// ascending order.
#include <cstdint>
#include <vector>

#include "stability/hessian.hpp"
#include "stability/symmetric_eigen.hpp"

namespace cytoquake::stability {

struct ModeSet {
  std::vector<double> eigenvalues;           ///< ascending, pN/nm
  std::vector<double> ipr;                   ///< inverse participation ratio of each unit mode
  std::vector<double> residuals;             ///< ||H v - lambda v|| / ||H||_F
  std::vector<std::uint32_t> component;      ///< connected component of each mode
  std::size_t num_components = 0;
  std::int64_t requested = 0, converged = 0;  ///< unconverged pairs are reported, not dropped
  double seconds = 0.0;
  std::vector<double> vectors;               ///< optional: column-major dofs x modes, global dofs
};

/// All 3N eigenpairs of h (requires an active SlepcSession). Throws SolverError.
ModeSet full_modes(const BlockHessian& h, bool keep_vectors = false);

}  // namespace cytoquake::stability

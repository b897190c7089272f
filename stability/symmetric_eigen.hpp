#pragma once
// Eigenvalues of a real symmetric sparse matrix through SLEPc. The solver is chosen at run
// time from the PETSc options database (EPSSetFromOptions), so `-eps_type ...` applies;
// without options a full spectrum uses SLEPc's dense LAPACK solver.
#include <cstdint>
#include <vector>

#include "stability/errors.hpp"

namespace cytoquake::stability {

struct MatrixEntry {
  std::int64_t row, col;
  double value;
};

struct Spectrum {
  std::vector<double> eigenvalues;  ///< ascending
  std::vector<double> residuals;    ///< ||H v - lambda v|| / ||H||_F, same order
  std::int64_t requested = 0;
  std::int64_t converged = 0;
};

/// All n eigenvalues of the symmetric matrix whose entries (both triangles; duplicates
/// are summed) are given. Requires an active SlepcSession; throws SolverError.
Spectrum full_spectrum(std::int64_t n, const std::vector<MatrixEntry>& entries);

}  // namespace cytoquake::stability

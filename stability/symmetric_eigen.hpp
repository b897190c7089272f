#pragma once
// Eigenpairs of a real symmetric sparse matrix through SLEPc. The solver is chosen at run
// time from the PETSc options database (EPSSetFromOptions), so `-eps_type ...` applies;
// without options a full spectrum uses SLEPc's dense LAPACK solver (EPSLAPACK).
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
  std::vector<double> ipr;          ///< inverse participation ratio (sum v_i^4)^-1 of the unit eigenvector
  std::vector<double> vectors;      ///< column-major n x converged, if requested
  std::int64_t requested = 0;
  std::int64_t converged = 0;
};

/// All n eigenpairs of the symmetric matrix whose entries (both triangles; duplicates are
/// summed) are given. Requires an active SlepcSession; throws SolverError.
Spectrum full_spectrum(std::int64_t n, const std::vector<MatrixEntry>& entries, bool keep_vectors = false);

/// (sum_i v_i^4)^-1 of v / |v|: 1 for a vector on one coordinate, n for a uniform one.
double inverse_participation_ratio(const double* v, std::size_t n);

}  // namespace cytoquake::stability

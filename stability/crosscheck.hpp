#pragma once
// Cross-check of eigensolvers on one Hessian: the K smallest eigenpairs by each solver,
// and for every pair of solvers the largest eigenvalue difference.
#include <cstdint>
#include <string>
#include <vector>

#include "stability/hessian.hpp"
#include "stability/modes.hpp"

namespace cytoquake::stability {

struct SolverRun {
  std::string name;                 ///< as requested: "lapack", "slicing", or an EPS type
  std::string solver;               ///< what SLEPc ran
  std::vector<double> eigenvalues;  ///< ascending
  double worst_residual = 0.0;
  std::int64_t requested = 0, converged = 0;
  double seconds = 0.0;
  std::string error;  ///< non-empty if the solver failed
};

struct SolverComparison {
  std::size_t a, b;           ///< indices into runs
  std::size_t compared = 0;   ///< eigenvalues compared; 0 unless both runs converged every pair
  double max_abs_diff = 0.0;  ///< pN/nm
  double max_rel_diff = 0.0;  ///< relative to max |lambda| of the compared eigenvalues
};

struct Crosscheck {
  std::vector<SolverRun> runs;
  std::vector<SolverComparison> pairs;
};

/// Known names: "lapack" (dense, all eigenpairs, then the K smallest), "slicing" (the
/// default K-smallest path), or any EPS type ("krylovschur", "lanczos", "lobpcg", ...). A
/// solver that fails is reported with its error, not dropped.
Crosscheck crosscheck(const BlockHessian& h, std::int64_t nev, const std::vector<std::string>& solvers);

}  // namespace cytoquake::stability

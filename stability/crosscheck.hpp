#pragma once
// Cross-check of eigensolvers on one Hessian: the K smallest eigenpairs by each solver, run by
// that solver on every connected component (the K smallest of each, merged), and for every
// pair of solvers the largest eigenvalue difference.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stability/hessian.hpp"
#include "stability/modes.hpp"

namespace cytoquake::stability {

/// The solver names crosscheck knows: "lapack" (dense, every pair, then the K smallest),
/// "slicing" (spectrum slicing, the default K-smallest path), and the SLEPc EPS types that
/// compute the smallest eigenpairs of a symmetric matrix.
const std::vector<std::string>& crosscheck_solvers();

/// One solver on one component.
struct ComponentRun {
  std::size_t component = 0;
  std::int64_t dofs = 0;
  std::int64_t requested = 0, converged = 0;
  std::string solver;  ///< what SLEPc ran
  double worst_residual = 0.0;
  double seconds = 0.0;
  std::string error;  ///< non-empty if the solver failed on this component
};

struct SolverRun {
  std::string name;                 ///< as requested: one of crosscheck_solvers()
  std::string solver;               ///< what SLEPc ran (the distinct ones over components)
  std::vector<double> eigenvalues;  ///< the K smallest over all components, ascending
  double worst_residual = 0.0;      ///< over the eigenvalues kept, relative to ||H||_F
  std::int64_t requested = 0, converged = 0;  ///< over all components
  double seconds = 0.0;
  std::string error;  ///< the first component's error, if any
  std::vector<ComponentRun> components;
};

struct SolverComparison {
  std::size_t a, b;           ///< indices into runs
  std::size_t compared = 0;   ///< eigenvalues compared; 0 unless both runs converged every pair
  double max_abs_diff = 0.0;  ///< pN/nm; NaN when nothing was compared
  double max_rel_diff = 0.0;  ///< relative to max |lambda| of the compared eigenvalues; NaN when nothing was compared
};

struct Crosscheck {
  std::size_t num_components = 0;
  std::vector<SolverRun> runs;
  std::vector<SolverComparison> pairs;
};

/// Called after each solver finished a component (for a progress line).
using CrosscheckProgress = std::function<void(const SolverRun& run, const ComponentRun& done, std::size_t components)>;

/// Throws std::invalid_argument naming an unknown solver (and the known ones). A solver
/// that fails on a component is reported with its error, not dropped.
Crosscheck crosscheck(const BlockHessian& h, std::int64_t nev, const std::vector<std::string>& solvers,
                      const CrosscheckProgress& progress = {});

}  // namespace cytoquake::stability

#include "stability/symmetric_eigen.hpp"

#include <slepceps.h>

#include <algorithm>
#include <numeric>

#include "stability/petsc_error.hpp"
#include "stability/slepc_session.hpp"

namespace cytoquake::stability {

namespace {

PetscErrorCode assemble(std::int64_t n, const std::vector<MatrixEntry>& entries, Mat* A) {
  PetscFunctionBeginUser;
  std::vector<PetscInt> nnz(static_cast<std::size_t>(n), 0);
  for (const auto& e : entries) ++nnz[static_cast<std::size_t>(e.row)];
  for (auto& c : nnz) c = std::min<PetscInt>(c, static_cast<PetscInt>(n));
  PetscCall(MatCreateSeqAIJ(PETSC_COMM_SELF, static_cast<PetscInt>(n), static_cast<PetscInt>(n), 0, nnz.data(), A));
  for (const auto& e : entries) {
    const PetscInt r = static_cast<PetscInt>(e.row), c = static_cast<PetscInt>(e.col);
    const PetscScalar v = e.value;
    PetscCall(MatSetValues(*A, 1, &r, 1, &c, &v, ADD_VALUES));
  }
  PetscCall(MatAssemblyBegin(*A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(*A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatSetOption(*A, MAT_SYMMETRIC, PETSC_TRUE));
  PetscFunctionReturn(0);
}

PetscErrorCode solve(Mat A, std::int64_t n, Spectrum* out) {
  PetscFunctionBeginUser;
  EPS eps;
  PetscCall(EPSCreate(PETSC_COMM_SELF, &eps));
  PetscCall(EPSSetOperators(eps, A, nullptr));
  PetscCall(EPSSetProblemType(eps, EPS_HEP));
  PetscCall(EPSSetType(eps, EPSLAPACK));
  PetscCall(EPSSetDimensions(eps, static_cast<PetscInt>(n), PETSC_DEFAULT, PETSC_DEFAULT));
  PetscCall(EPSSetWhichEigenpairs(eps, EPS_SMALLEST_REAL));
  PetscCall(EPSSetFromOptions(eps));
  PetscCall(EPSSolve(eps));
  PetscInt nconv = 0;
  PetscCall(EPSGetConverged(eps, &nconv));
  PetscReal anorm = 0.0;
  PetscCall(MatNorm(A, NORM_FROBENIUS, &anorm));
  out->requested = n;
  out->converged = nconv;
  std::vector<std::pair<double, double>> pairs;
  for (PetscInt i = 0; i < nconv; ++i) {
    PetscScalar kr, ki;
    PetscCall(EPSGetEigenvalue(eps, i, &kr, &ki));
    PetscReal err = 0.0;
    PetscCall(EPSComputeError(eps, i, EPS_ERROR_ABSOLUTE, &err));
    pairs.emplace_back(PetscRealPart(kr), anorm > 0 ? err / anorm : err);
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [v, r] : pairs) {
    out->eigenvalues.push_back(v);
    out->residuals.push_back(r);
  }
  PetscCall(EPSDestroy(&eps));
  PetscFunctionReturn(0);
}

}  // namespace

Spectrum full_spectrum(std::int64_t n, const std::vector<MatrixEntry>& entries) {
  if (!SlepcSession::active()) throw SolverError("full_spectrum: no active SlepcSession");
  if (n <= 0) throw SolverError("full_spectrum: empty matrix (n = " + std::to_string(n) + ")");
  for (const auto& e : entries)
    if (e.row < 0 || e.row >= n || e.col < 0 || e.col >= n)
      throw SolverError("full_spectrum: entry (" + std::to_string(e.row) + ", " + std::to_string(e.col) +
                        ") outside [0, " + std::to_string(n) + ")");
  Mat A = nullptr;
  throw_on_error(assemble(n, entries, &A), "assembling the matrix");
  Spectrum s;
  const PetscErrorCode ierr = solve(A, n, &s);
  MatDestroy(&A);
  throw_on_error(ierr, "EPSSolve");
  return s;
}

}  // namespace cytoquake::stability

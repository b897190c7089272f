#include "stability/symmetric_eigen.hpp"

#include <slepceps.h>

#include <algorithm>
#include <numeric>

#include "stability/petsc_error.hpp"
#include "stability/slepc_session.hpp"

namespace cytoquake::stability {

namespace {

// DSHEP method index of divide and conquer (SLEPc: 0 QR, 1 MRRR, 2 divide and conquer).
constexpr PetscInt kDsDivideAndConquer = 2;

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

PetscErrorCode solve(Mat A, std::int64_t n, bool keep_vectors, Spectrum* out) {
  PetscFunctionBeginUser;
  EPS eps;
  PetscCall(EPSCreate(PETSC_COMM_SELF, &eps));
  PetscCall(EPSSetOperators(eps, A, nullptr));
  PetscCall(EPSSetProblemType(eps, EPS_HEP));
  PetscCall(EPSSetType(eps, EPSLAPACK));
  PetscCall(EPSSetDimensions(eps, static_cast<PetscInt>(n), PETSC_DEFAULT, PETSC_DEFAULT));
  PetscCall(EPSSetWhichEigenpairs(eps, EPS_SMALLEST_REAL));
  // Divide and conquer for the dense symmetric problem (what LAPACK's dsyevd does): 2.4x
  // faster than SLEPc's default QR iteration at 1650 dofs (docs/performance.md).
  DS ds;
  PetscCall(EPSGetDS(eps, &ds));
  PetscCall(DSSetMethod(ds, kDsDivideAndConquer));
  PetscCall(EPSSetFromOptions(eps));
  PetscCall(EPSSolve(eps));
  PetscInt nconv = 0;
  PetscCall(EPSGetConverged(eps, &nconv));
  PetscReal anorm = 0.0;
  PetscCall(MatNorm(A, NORM_FROBENIUS, &anorm));
  out->requested = n;
  out->converged = nconv;
  Vec v;
  PetscCall(MatCreateVecs(A, &v, nullptr));
  struct Pair {
    double value, residual, ipr;
    PetscInt index;
  };
  std::vector<Pair> pairs;
  for (PetscInt i = 0; i < nconv; ++i) {
    PetscScalar kr, ki;
    PetscCall(EPSGetEigenpair(eps, i, &kr, &ki, v, nullptr));
    PetscReal err = 0.0;
    PetscCall(EPSComputeError(eps, i, EPS_ERROR_ABSOLUTE, &err));
    const PetscScalar* a;
    PetscCall(VecGetArrayRead(v, &a));
    const double r = inverse_participation_ratio(a, static_cast<std::size_t>(n));
    PetscCall(VecRestoreArrayRead(v, &a));
    pairs.push_back({PetscRealPart(kr), anorm > 0 ? err / anorm : err, r, i});
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.value < b.value; });
  if (keep_vectors) out->vectors.resize(static_cast<std::size_t>(n) * pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    out->eigenvalues.push_back(pairs[k].value);
    out->residuals.push_back(pairs[k].residual);
    out->ipr.push_back(pairs[k].ipr);
    if (keep_vectors) {
      PetscScalar kr, ki;
      PetscCall(EPSGetEigenpair(eps, pairs[k].index, &kr, &ki, v, nullptr));
      PetscReal vn = 0.0;
      PetscCall(VecNorm(v, NORM_2, &vn));
      const PetscScalar* a;
      PetscCall(VecGetArrayRead(v, &a));
      for (std::int64_t i = 0; i < n; ++i) out->vectors[k * static_cast<std::size_t>(n) + i] = a[i] / vn;
      PetscCall(VecRestoreArrayRead(v, &a));
    }
  }
  PetscCall(VecDestroy(&v));
  PetscCall(EPSDestroy(&eps));
  PetscFunctionReturn(0);
}

}  // namespace

Spectrum full_spectrum(std::int64_t n, const std::vector<MatrixEntry>& entries, bool keep_vectors) {
  if (!SlepcSession::active()) throw SolverError("full_spectrum: no active SlepcSession");
  if (n <= 0) throw SolverError("full_spectrum: empty matrix (n = " + std::to_string(n) + ")");
  for (const auto& e : entries)
    if (e.row < 0 || e.row >= n || e.col < 0 || e.col >= n)
      throw SolverError("full_spectrum: entry (" + std::to_string(e.row) + ", " + std::to_string(e.col) +
                        ") outside [0, " + std::to_string(n) + ")");
  Mat A = nullptr;
  throw_on_error(assemble(n, entries, &A), "assembling the matrix");
  Spectrum s;
  const PetscErrorCode ierr = solve(A, n, keep_vectors, &s);
  MatDestroy(&A);
  throw_on_error(ierr, "EPSSolve");
  return s;
}

double inverse_participation_ratio(const double* v, std::size_t n) {
  double s2 = 0.0, s4 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double q = v[i] * v[i];
    s2 += q;
    s4 += q * q;
  }
  return s4 > 0.0 ? s2 * s2 / s4 : 0.0;
}

}  // namespace cytoquake::stability

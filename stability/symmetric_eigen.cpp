#include "stability/symmetric_eigen.hpp"

#include <slepceps.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "stability/petsc_error.hpp"
#include "stability/slepc_session.hpp"

namespace cytoquake::stability {

namespace {

// DSHEP method index of divide and conquer (SLEPc: 0 QR, 1 MRRR, 2 divide and conquer).
constexpr PetscInt kDsDivideAndConquer = 2;
// Relative spacing of the shift below the lowest eigenvalue for the K smallest (see below).
constexpr double kShiftMargin = 1e-3;
// Spectrum slicing: eigenpairs sought per shift, and the Krylov subspace for them. SLEPc's
// default (nev 40) spends most of the 100-smallest solve at 165,000 dofs on long restarts
// around each shift; 12 per shift with a subspace of 24 cut that solve from 17 s to 7 s
// (docs/performance.md). SLEPc needs nev >= 10 for slicing. `-eps_krylovschur_nev` etc.
// still override.
constexpr PetscInt kSliceNev = 12;
constexpr PetscInt kSliceNcv = 24;
constexpr int kMaxShiftSearch = 60;
constexpr int kMaxBisections = 12;
constexpr PetscInt kForcedSolverMaxIterations = 1000;

// Assembles the matrix on `comm`: rows are split between the processes (PETSc's default
// split); every process holds all entries and inserts the rows it owns.
PetscErrorCode assemble(MPI_Comm comm, std::int64_t n, const std::vector<MatrixEntry>& entries, Mat* A) {
  PetscFunctionBeginUser;
  PetscInt N = static_cast<PetscInt>(n), nlocal = PETSC_DECIDE;
  PetscCall(PetscSplitOwnership(comm, &nlocal, &N));
  PetscInt rend = 0;
  PetscCallMPI(MPI_Scan(&nlocal, &rend, 1, MPIU_INT, MPI_SUM, comm));
  const PetscInt rstart = rend - nlocal;
  std::vector<PetscInt> d_nnz(static_cast<std::size_t>(nlocal), 1), o_nnz(static_cast<std::size_t>(nlocal), 0);
  for (const auto& e : entries) {
    if (e.row < rstart || e.row >= rend) continue;
    auto& slot = (e.col >= rstart && e.col < rend) ? d_nnz : o_nnz;
    ++slot[static_cast<std::size_t>(e.row - rstart)];
  }
  for (auto& c : d_nnz) c = std::min(c, nlocal);
  for (auto& c : o_nnz) c = std::min(c, N - nlocal);
  PetscCall(MatCreate(comm, A));
  PetscCall(MatSetSizes(*A, nlocal, nlocal, N, N));
  // MPIAIJ also on one process: PETSc 3.18 converts SEQAIJ for MUMPS's symmetric
  // factorisation several times slower (docs/stability.md, "MPI").
  PetscCall(MatSetType(*A, MATMPIAIJ));
  PetscCall(MatSeqAIJSetPreallocation(*A, 0, d_nnz.data()));
  PetscCall(MatMPIAIJSetPreallocation(*A, 0, d_nnz.data(), 0, o_nnz.data()));
  PetscCall(MatSetOption(*A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
  for (PetscInt i = rstart; i < rend; ++i) {
    const PetscScalar zero = 0.0;  // an explicit diagonal, so that shifts keep the pattern
    PetscCall(MatSetValues(*A, 1, &i, 1, &i, &zero, ADD_VALUES));
  }
  for (const auto& e : entries) {
    if (e.row < rstart || e.row >= rend) continue;
    const PetscInt r = static_cast<PetscInt>(e.row), c = static_cast<PetscInt>(e.col);
    const PetscScalar v = e.value;
    PetscCall(MatSetValues(*A, 1, &r, 1, &c, &v, ADD_VALUES));
  }
  PetscCall(MatAssemblyBegin(*A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(*A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatSetOption(*A, MAT_SYMMETRIC, PETSC_TRUE));
  PetscCall(MatSetOption(*A, MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
  PetscFunctionReturn(0);
}

// (sum v_i^2)^2 / sum v_i^4 of a distributed vector.
PetscErrorCode vec_ipr(Vec v, double* ipr) {
  PetscFunctionBeginUser;
  PetscInt nloc = 0;
  PetscCall(VecGetLocalSize(v, &nloc));
  const PetscScalar* a;
  PetscCall(VecGetArrayRead(v, &a));
  double local[2] = {0.0, 0.0}, global[2] = {0.0, 0.0};
  for (PetscInt i = 0; i < nloc; ++i) {
    const double q = a[i] * a[i];
    local[0] += q;
    local[1] += q * q;
  }
  PetscCall(VecRestoreArrayRead(v, &a));
  MPI_Comm comm;
  PetscCall(PetscObjectGetComm(reinterpret_cast<PetscObject>(v), &comm));
  PetscCallMPI(MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, comm));
  *ipr = global[1] > 0.0 ? global[0] * global[0] / global[1] : 0.0;
  PetscFunctionReturn(0);
}

// Shift-and-invert with a direct LDL^T (Cholesky for symmetric matrices) from MUMPS, which
// also handles indefinite shifted matrices and reports inertia.
PetscErrorCode use_shift_invert(EPS eps, double sigma) {
  PetscFunctionBeginUser;
  ST st;
  KSP ksp;
  PC pc;
  PetscCall(EPSGetST(eps, &st));
  PetscCall(STSetType(st, STSINVERT));
  PetscCall(EPSSetTarget(eps, sigma));
  PetscCall(STGetKSP(st, &ksp));
  PetscCall(KSPSetType(ksp, KSPPREONLY));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCCHOLESKY));
  PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  PetscFunctionReturn(0);
}

// Number of eigenvalues of A below sigma, from the inertia of an LDL^T of A - sigma I. One
// counter serves many shifts: the copy of A keeps its nonzero pattern, so after the first
// count MUMPS redoes only the numeric factorisation.
class InertiaCounter {
 public:
  PetscErrorCode init(Mat A) {
    PetscFunctionBeginUser;
    A_ = A;
    PetscCall(MatDuplicate(A, MAT_COPY_VALUES, &B_));
    MPI_Comm comm;
    PetscCall(PetscObjectGetComm(reinterpret_cast<PetscObject>(A), &comm));
    PetscCall(KSPCreate(comm, &ksp_));
    PetscCall(KSPSetType(ksp_, KSPPREONLY));
    PetscCall(KSPGetPC(ksp_, &pc_));
    PetscCall(PCSetType(pc_, PCCHOLESKY));
    PetscCall(PCFactorSetMatSolverType(pc_, MATSOLVERMUMPS));
    PetscFunctionReturn(0);
  }
  PetscErrorCode count(double sigma, PetscInt* nneg) {
    PetscFunctionBeginUser;
    PetscCall(MatCopy(A_, B_, SAME_NONZERO_PATTERN));
    PetscCall(MatShift(B_, -sigma));
    PetscCall(MatSetOption(B_, MAT_SYMMETRIC, PETSC_TRUE));
    PetscCall(KSPSetOperators(ksp_, B_, B_));
    if (first_) {
      PetscCall(PCFactorSetUpMatSolverType(pc_));
      Mat F;
      PetscCall(PCFactorGetMatrix(pc_, &F));
      // MUMPS reports inertia only with null-pivot detection on (ICNTL(24)), and needs the
      // root node factored without ScaLAPACK (ICNTL(13)) for the count to be exact.
      PetscCall(MatMumpsSetIcntl(F, 24, 1));
      PetscCall(MatMumpsSetIcntl(F, 13, 1));
      first_ = false;
    }
    PetscCall(KSPSetUp(ksp_));
    Mat F;
    PetscCall(PCFactorGetMatrix(pc_, &F));
    PetscInt nzero = 0, npos = 0;
    PetscCall(MatGetInertia(F, nneg, &nzero, &npos));
    PetscFunctionReturn(0);
  }
  ~InertiaCounter() {
    if (ksp_) KSPDestroy(&ksp_);
    if (B_) MatDestroy(&B_);
  }

 private:
  Mat A_ = nullptr, B_ = nullptr;
  KSP ksp_ = nullptr;
  PC pc_ = nullptr;
  bool first_ = true;
};

// A shift strictly below the spectrum: start under the smallest Gershgorin-free guess and
// move down until the inertia count is zero. With every eigenvalue above sigma, the
// eigenvalues nearest sigma (EPS_TARGET_REAL) are the algebraically smallest.
PetscErrorCode shift_below_spectrum(Mat A, InertiaCounter& counter, double* sigma) {
  PetscFunctionBeginUser;
  PetscReal fro = 0.0;
  PetscCall(MatNorm(A, NORM_FROBENIUS, &fro));
  PetscInt nrows = 0;
  PetscCall(MatGetSize(A, &nrows, nullptr));
  // Typical eigenvalue scale ||H||_F / sqrt(n); start a small fraction of it below zero.
  double step = kShiftMargin * (fro > 0 ? fro / std::sqrt(static_cast<double>(nrows)) : 1.0);
  double s = -step;
  for (int it = 0; it < kMaxShiftSearch; ++it) {
    PetscInt nneg = 0;
    PetscCall(counter.count(s, &nneg));
    if (nneg == 0) {
      *sigma = s;
      PetscFunctionReturn(0);
    }
    step *= 4.0;
    s -= step;
  }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_CONV_FAILED, "no shift below the spectrum found");
}

// An upper end b > a with count_below(b) >= k: grow the interval geometrically, then halve
// it while it holds more than 1.25 k eigenvalues (each extra eigenvalue costs slicing work).
PetscErrorCode slice_holding(Mat A, InertiaCounter& counter, double a, PetscInt k, double* b) {
  PetscFunctionBeginUser;
  PetscReal fro = 0.0;
  PetscCall(MatNorm(A, NORM_FROBENIUS, &fro));
  PetscInt nrows = 0;
  PetscCall(MatGetSize(A, &nrows, nullptr));
  double width = std::abs(a) > 0 ? std::abs(a) : kShiftMargin * fro / std::sqrt(static_cast<double>(nrows));
  PetscInt count = 0;
  for (int it = 0; it < kMaxShiftSearch; ++it) {
    PetscCall(counter.count(a + width, &count));
    if (count >= k) break;
    width *= 2.0;
  }
  PetscCheck(count >= k, PETSC_COMM_SELF, PETSC_ERR_CONV_FAILED, "no interval holding %d eigenvalues found",
             static_cast<int>(k));
  double lo = 0.0, hi = width;  // count(a + lo) < k <= count(a + hi)
  for (int it = 0; it < kMaxBisections && 4 * count > 5 * k; ++it) {
    const double mid = 0.5 * (lo + hi);
    PetscInt c = 0;
    PetscCall(counter.count(a + mid, &c));
    if (c >= k) {
      hi = mid;
      count = c;
    } else {
      lo = mid;
    }
  }
  *b = a + hi;
  PetscFunctionReturn(0);
}

PetscErrorCode configure(EPS eps, Mat A, std::int64_t n, const SpectrumRequest& req, bool distributed) {
  PetscFunctionBeginUser;
  const auto nev = static_cast<PetscInt>(std::min<std::int64_t>(req.nev, n));
  switch (req.kind) {
    case SpectrumRequest::Kind::Full: {
      // Serial: SLEPc's LAPACK wrapper. Distributed: ScaLAPACK's dense solver on the
      // process grid (SLEPc's EPSSCALAPACK).
      PetscCall(EPSSetType(eps, distributed ? EPSSCALAPACK : EPSLAPACK));
      PetscCall(EPSSetDimensions(eps, static_cast<PetscInt>(n), PETSC_DEFAULT, PETSC_DEFAULT));
      PetscCall(EPSSetWhichEigenpairs(eps, EPS_SMALLEST_REAL));
      // Divide and conquer for the dense problem (LAPACK's dsyevd algorithm): 2.4x faster
      // than SLEPc's default QR iteration at 1650 dofs (docs/performance.md).
      DS ds;
      PetscCall(EPSGetDS(eps, &ds));
      PetscCall(DSSetMethod(ds, kDsDivideAndConquer));
      break;
    }
    case SpectrumRequest::Kind::Largest:
      PetscCall(EPSSetType(eps, EPSKRYLOVSCHUR));
      PetscCall(EPSSetDimensions(eps, nev, PETSC_DEFAULT, PETSC_DEFAULT));
      PetscCall(EPSSetWhichEigenpairs(eps, EPS_LARGEST_REAL));
      break;
    case SpectrumRequest::Kind::Smallest: {
      if (!req.eps_type.empty()) {
        PetscCall(EPSSetType(eps, req.eps_type.c_str()));
        PetscCall(EPSSetDimensions(eps, nev, PETSC_DEFAULT, PETSC_DEFAULT));
        const bool krylov = req.eps_type == EPSKRYLOVSCHUR || req.eps_type == EPSLANCZOS || req.eps_type == EPSARNOLDI;
        if (req.eps_type == EPSLANCZOS) PetscCall(EPSLanczosSetReorthog(eps, EPS_LANCZOS_REORTHOG_FULL));
        // The soft-mode cluster needs more restarts than SLEPc's default of 100.
        PetscCall(EPSSetTolerances(eps, PETSC_DEFAULT, kForcedSolverMaxIterations));
        if (krylov) {
          InertiaCounter counter;
          PetscCall(counter.init(A));
          double sigma = 0.0;
          PetscCall(shift_below_spectrum(A, counter, &sigma));
          PetscCall(use_shift_invert(eps, sigma));
          PetscCall(EPSSetWhichEigenpairs(eps, EPS_TARGET_REAL));
        } else {
          PetscCall(EPSSetWhichEigenpairs(eps, EPS_SMALLEST_REAL));
        }
        break;
      }
      // The K algebraically smallest as a spectrum slice [a, b]: a below the spectrum, b
      // with at least K eigenvalues below it, both from inertia counts. Slicing converges
      // where a single shift-and-invert run stalls on the dense cluster of soft modes near 0
      // (8.9 s against 1.2 s for the 100 smallest at 16,500 dofs, docs/performance.md).
      double a = 0.0, b = 0.0;
      InertiaCounter counter;
      PetscCall(counter.init(A));
      PetscCall(shift_below_spectrum(A, counter, &a));
      PetscCall(slice_holding(A, counter, a, nev, &b));
      PetscCall(EPSSetType(eps, EPSKRYLOVSCHUR));
      PetscCall(EPSSetWhichEigenpairs(eps, EPS_ALL));
      PetscCall(EPSSetInterval(eps, a, b));
      PetscCall(EPSKrylovSchurSetDimensions(eps, kSliceNev, kSliceNcv, PETSC_DEFAULT));
      PetscCall(use_shift_invert(eps, 0.5 * (a + b)));
      break;
    }
    case SpectrumRequest::Kind::Target:
      PetscCall(EPSSetType(eps, EPSKRYLOVSCHUR));
      PetscCall(EPSSetDimensions(eps, nev, PETSC_DEFAULT, PETSC_DEFAULT));
      PetscCall(use_shift_invert(eps, req.target));
      PetscCall(EPSSetWhichEigenpairs(eps, EPS_TARGET_MAGNITUDE));
      break;
    case SpectrumRequest::Kind::Interval:
      // Spectrum slicing: Krylov-Schur with shift-and-invert at several shifts, the inertia
      // of each LDL^T telling how many eigenvalues lie in each slice.
      PetscCall(EPSSetType(eps, EPSKRYLOVSCHUR));
      PetscCall(EPSSetWhichEigenpairs(eps, EPS_ALL));
      PetscCall(EPSSetInterval(eps, req.lo, req.hi));
      PetscCall(EPSKrylovSchurSetDimensions(eps, kSliceNev, kSliceNcv, PETSC_DEFAULT));
      PetscCall(use_shift_invert(eps, 0.5 * (req.lo + req.hi)));
      break;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode solve(Mat A, std::int64_t n, const SpectrumRequest& req, Spectrum* out) {
  PetscFunctionBeginUser;
  EPS eps;
  MPI_Comm comm;
  PetscCall(PetscObjectGetComm(reinterpret_cast<PetscObject>(A), &comm));
  PetscMPIInt nproc = 1;
  PetscCallMPI(MPI_Comm_size(comm, &nproc));
  PetscCall(EPSCreate(comm, &eps));
  PetscCall(EPSSetOperators(eps, A, nullptr));
  PetscCall(EPSSetProblemType(eps, EPS_HEP));
  PetscCall(configure(eps, A, n, req, nproc > 1));
  PetscCall(EPSSetFromOptions(eps));
  PetscCall(EPSSolve(eps));
  {
    EPSType type;
    ST st;
    STType sttype;
    PetscCall(EPSGetType(eps, &type));
    PetscCall(EPSGetST(eps, &st));
    PetscCall(STGetType(st, &sttype));
    out->solver = std::string(type) + "/" + sttype;
  }
  PetscInt nconv = 0;
  PetscCall(EPSGetConverged(eps, &nconv));
  PetscReal anorm = 0.0;
  PetscCall(MatNorm(A, NORM_FROBENIUS, &anorm));
  PetscInt nev = 0;
  PetscCall(EPSGetDimensions(eps, &nev, nullptr, nullptr));
  if (req.kind == SpectrumRequest::Kind::Smallest) nev = static_cast<PetscInt>(std::min<std::int64_t>(req.nev, n));
  out->requested = req.kind == SpectrumRequest::Kind::Interval ? nconv : nev;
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
    double r = 0.0;
    PetscCall(vec_ipr(v, &r));
    pairs.push_back({PetscRealPart(kr), anorm > 0 ? err / anorm : err, r, i});
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.value < b.value; });
  // Krylov solvers may converge more pairs than asked for; deliver exactly the ones requested.
  if (req.kind == SpectrumRequest::Kind::Smallest && static_cast<PetscInt>(pairs.size()) > nev) pairs.resize(nev);
  if (req.kind == SpectrumRequest::Kind::Largest && static_cast<PetscInt>(pairs.size()) > nev)
    pairs.erase(pairs.begin(), pairs.end() - nev);
  if (req.kind == SpectrumRequest::Kind::Target && static_cast<PetscInt>(pairs.size()) > nev) {
    std::stable_sort(pairs.begin(), pairs.end(), [&](const Pair& a, const Pair& b) {
      return std::abs(a.value - req.target) < std::abs(b.value - req.target);
    });
    pairs.resize(nev);
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.value < b.value; });
  }
  // Degenerate eigenvalues (closer than the gap) span a subspace in which the solver's basis
  // is arbitrary, and so is each vector's r: every mode of the cluster gets the subspace's
  // participation per mode, m / sum_d P_dd^2 with P the projector on the subspace (r for m = 1).
  const double gap = std::max(req.degenerate_gap, kRoundingGap * anorm);
  for (std::size_t first = 0; first < pairs.size();) {
    std::size_t last = first + 1;
    while (last < pairs.size() && pairs[last].value - pairs[last - 1].value <= gap) ++last;
    if (last - first >= 2) {
      Vec p, q;
      PetscCall(VecDuplicate(v, &p));
      PetscCall(VecDuplicate(v, &q));
      PetscCall(VecSet(p, 0.0));
      for (std::size_t k = first; k < last; ++k) {
        PetscScalar kr, ki;
        PetscCall(EPSGetEigenpair(eps, pairs[k].index, &kr, &ki, v, nullptr));
        PetscCall(VecNormalize(v, nullptr));
        PetscCall(VecPointwiseMult(q, v, v));
        PetscCall(VecAXPY(p, 1.0, q));
      }
      PetscScalar sum_p2 = 0.0;
      PetscCall(VecDot(p, p, &sum_p2));
      const double m = static_cast<double>(last - first);
      for (std::size_t k = first; k < last; ++k) pairs[k].ipr = sum_p2 > 0.0 ? m / PetscRealPart(sum_p2) : 0.0;
      PetscCall(VecDestroy(&p));
      PetscCall(VecDestroy(&q));
    }
    first = last;
  }
  out->converged = static_cast<std::int64_t>(pairs.size());
  if (req.vectors) out->vectors.resize(static_cast<std::size_t>(n) * pairs.size());
  VecScatter to_all = nullptr;
  Vec vall = nullptr;
  if (req.vectors) PetscCall(VecScatterCreateToAll(v, &to_all, &vall));
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    out->eigenvalues.push_back(pairs[k].value);
    out->residuals.push_back(pairs[k].residual);
    out->ipr.push_back(pairs[k].ipr);
    if (req.vectors) {
      PetscScalar kr, ki;
      PetscCall(EPSGetEigenpair(eps, pairs[k].index, &kr, &ki, v, nullptr));
      PetscReal vn = 0.0;
      PetscCall(VecNorm(v, NORM_2, &vn));
      PetscCall(VecScatterBegin(to_all, v, vall, INSERT_VALUES, SCATTER_FORWARD));
      PetscCall(VecScatterEnd(to_all, v, vall, INSERT_VALUES, SCATTER_FORWARD));
      const PetscScalar* a;
      PetscCall(VecGetArrayRead(vall, &a));
      for (std::int64_t i = 0; i < n; ++i) out->vectors[k * static_cast<std::size_t>(n) + i] = a[i] / vn;
      PetscCall(VecRestoreArrayRead(vall, &a));
    }
  }
  if (to_all) PetscCall(VecScatterDestroy(&to_all));
  if (vall) PetscCall(VecDestroy(&vall));
  PetscCall(VecDestroy(&v));
  PetscCall(EPSDestroy(&eps));
  PetscFunctionReturn(0);
}

}  // namespace

std::string SpectrumRequest::describe() const {
  std::ostringstream os;
  switch (kind) {
    case Kind::Full:
      os << "full";
      break;
    case Kind::Smallest:
      os << nev << " smallest";
      break;
    case Kind::Largest:
      os << nev << " largest";
      break;
    case Kind::Target:
      os << nev << " nearest " << target;
      break;
    case Kind::Interval:
      os << "interval [" << lo << ", " << hi << "]";
      break;
  }
  return os.str();
}

Spectrum solve_spectrum(std::int64_t n, const std::vector<MatrixEntry>& entries, const SpectrumRequest& req) {
  if (!SlepcSession::active()) throw SolverError("solve_spectrum: no active SlepcSession");
  if (n <= 0) throw SolverError("solve_spectrum: empty matrix (n = " + std::to_string(n) + ")");
  if (req.kind != SpectrumRequest::Kind::Full && req.kind != SpectrumRequest::Kind::Interval && req.nev < 1)
    throw SolverError("solve_spectrum: nev = " + std::to_string(req.nev) + " must be >= 1");
  if (req.kind == SpectrumRequest::Kind::Interval && !(req.lo < req.hi))
    throw SolverError("solve_spectrum: interval [" + std::to_string(req.lo) + ", " + std::to_string(req.hi) +
                      "] must have lo < hi");
  for (const auto& e : entries)
    if (e.row < 0 || e.row >= n || e.col < 0 || e.col >= n)
      throw SolverError("solve_spectrum: entry (" + std::to_string(e.row) + ", " + std::to_string(e.col) +
                        ") outside [0, " + std::to_string(n) + ")");
  Mat A = nullptr;
  throw_on_error(assemble(req.local ? PETSC_COMM_SELF : PETSC_COMM_WORLD, n, entries, &A), "assembling the matrix");
  Spectrum s;
  const PetscErrorCode ierr = solve(A, n, req, &s);
  MatDestroy(&A);
  throw_on_error(ierr, ("EPSSolve (" + req.describe() + ")").c_str());
  return s;
}

namespace {
PetscErrorCode probe(Mat A, const std::vector<double>& shifts, InertiaProbe* out) {
  PetscFunctionBeginUser;
  InertiaCounter counter;
  PetscCall(counter.init(A));
  PetscCall(shift_below_spectrum(A, counter, &out->below_spectrum));
  for (const double s : shifts) {
    PetscInt nneg = 0;
    PetscCall(counter.count(s, &nneg));
    out->counts.push_back(nneg);
  }
  PetscFunctionReturn(0);
}
}  // namespace

InertiaProbe probe_inertia(std::int64_t n, const std::vector<MatrixEntry>& entries, const std::vector<double>& shifts,
                           bool local) {
  if (!SlepcSession::active()) throw SolverError("probe_inertia: no active SlepcSession");
  if (n <= 0) throw SolverError("probe_inertia: empty matrix");
  Mat A = nullptr;
  throw_on_error(assemble(local ? PETSC_COMM_SELF : PETSC_COMM_WORLD, n, entries, &A), "assembling the matrix");
  InertiaProbe p;
  const PetscErrorCode ierr = probe(A, shifts, &p);
  MatDestroy(&A);
  throw_on_error(ierr, "inertia count");
  return p;
}

Spectrum full_spectrum(std::int64_t n, const std::vector<MatrixEntry>& entries, bool keep_vectors) {
  SpectrumRequest r = SpectrumRequest::full();
  r.vectors = keep_vectors;
  return solve_spectrum(n, entries, r);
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

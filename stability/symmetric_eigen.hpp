#pragma once
// Eigenpairs of a real symmetric sparse matrix through SLEPc: the full spectrum, the K
// smallest, the K largest, the K nearest a target, or every eigenvalue in an interval
// (spectrum slicing). Defaults are set first and EPSSetFromOptions is called last, so PETSc
// options (`-eps_type lobpcg`, `-st_type ...`, `-eps_tol ...`) override them at run time.
#include <cstdint>
#include <string>
#include <vector>

#include "stability/errors.hpp"

namespace cytoquake::stability {

struct MatrixEntry {
  std::int64_t row, col;
  double value;
};

/// Under MPI, solve_modes solves a component from this many dofs on with all processes
/// together and a smaller one on one process (components shared out among the processes):
/// partial spectra (parallel MUMPS) pay from a few thousand dofs, dense ones (ScaLAPACK) lose
/// to one process's LAPACK at every size a dense solve fits one process (docs/stability.md,
/// "MPI", has the measurements).
inline constexpr std::int64_t kDistributedSparseDofs = 4000;
inline constexpr std::int64_t kDistributedDenseDofs = 20000;

struct SpectrumRequest {
  enum class Kind { Full, Smallest, Largest, Target, Interval };
  Kind kind = Kind::Full;
  std::int64_t nev = 0;       ///< Smallest / Largest / Target: number of eigenpairs
  double target = 0.0;        ///< Target: pN/nm
  double lo = 0.0, hi = 0.0;  ///< Interval: [lo, hi] pN/nm
  bool vectors = false;       ///< keep the unit eigenvectors
  /// Smallest only: force an EPS type (e.g. "lanczos", "lobpcg") instead of the default
  /// spectrum slicing; Krylov types then run shift-and-invert below the spectrum, the
  /// preconditioned ones (lobpcg, rqcg, gd, jd) their own iteration towards the smallest.
  std::string eps_type;
  /// Solve on this process alone (PETSC_COMM_SELF) instead of all processes of the session;
  /// every process then computes the same result redundantly (small problems).
  bool local = false;
  /// pN/nm: consecutive eigenvalues closer than this, or than kRoundingGap ||A||_F, form one
  /// degenerate cluster, whose modes get the participation of their subspace (Spectrum::ipr).
  double degenerate_gap = 0.0;
  /// solve_modes under MPI: components from this many dofs on are solved by all processes;
  /// 0: kDistributedSparseDofs for partial solves, kDistributedDenseDofs for dense ones.
  std::int64_t distributed_dofs = 0;

  static SpectrumRequest full() { return {}; }
  static SpectrumRequest smallest(std::int64_t k) { return make(Kind::Smallest, k); }
  static SpectrumRequest largest(std::int64_t k) { return make(Kind::Largest, k); }
  static SpectrumRequest nearest(std::int64_t k, double t) {
    SpectrumRequest r = make(Kind::Target, k);
    r.target = t;
    return r;
  }
  static SpectrumRequest interval(double a, double b) {
    SpectrumRequest r = make(Kind::Interval, 0);
    r.lo = a;
    r.hi = b;
    return r;
  }
  std::string describe() const;

 private:
  static SpectrumRequest make(Kind k, std::int64_t n) {
    SpectrumRequest r;
    r.kind = k;
    r.nev = n;
    return r;
  }
};

/// Eigenvalues closer than this times ||A||_F are degenerate to rounding whatever
/// SpectrumRequest::degenerate_gap says (dense solvers resolve eigenvalues to about
/// n eps ||A||; this is a few thousand eps).
inline constexpr double kRoundingGap = 1e-12;

struct Spectrum {
  std::vector<double> eigenvalues;  ///< ascending
  std::vector<double> residuals;    ///< ||H v - lambda v|| / ||H||_F, same order
  /// r = (sum v_i^4)^-1 of the unit eigenvector, 1 to n: the reference study's "inverse
  /// participation ratio" (a participation number; docs/stability.md keeps the study's name).
  /// For the m modes of a degenerate cluster, m / sum_i P_ii^2 with P the projector on their
  /// subspace: the same for any basis of it, and r itself for m = 1.
  std::vector<double> ipr;
  std::vector<double> vectors;      ///< column-major n x size(), if requested
  std::int64_t requested = 0;       ///< eigenpairs asked for (for an interval: found by the inertia count)
  std::int64_t converged = 0;       ///< eigenpairs delivered
  std::string solver;               ///< EPS type and spectral transform used
};

/// The requested part of the spectrum of the symmetric n x n matrix given by its entries
/// (both triangles; duplicates are summed). Requires an active SlepcSession; throws SolverError.
Spectrum solve_spectrum(std::int64_t n, const std::vector<MatrixEntry>& entries, const SpectrumRequest& req);

/// Inertia of the matrix at several shifts (LDL^T of A - sigma I by MUMPS; one symbolic
/// factorisation serves every shift): how many eigenvalues lie below each shift, and a shift
/// below the whole spectrum. Requires an active SlepcSession; throws SolverError.
struct InertiaProbe {
  double below_spectrum = 0.0;        ///< pN/nm, no eigenvalue below it
  std::vector<std::int64_t> counts;   ///< eigenvalues below shifts[k]
};
InertiaProbe probe_inertia(std::int64_t n, const std::vector<MatrixEntry>& entries, const std::vector<double>& shifts,
                           bool local);

/// All n eigenpairs (SpectrumRequest::full()).
Spectrum full_spectrum(std::int64_t n, const std::vector<MatrixEntry>& entries, bool keep_vectors = false);

/// (sum_i v_i^4)^-1 of v / |v|: 1 for a vector on one coordinate, n for a uniform one.
double inverse_participation_ratio(const double* v, std::size_t n);

}  // namespace cytoquake::stability

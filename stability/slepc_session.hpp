#pragma once
// Process-wide SLEPc (and PETSc, MPI) initialisation. Create exactly one SlepcSession in
// main() before any stability work; it finalises on destruction. The arguments given to
// it (everything after `--` on the cytoquake command line) go to the PETSc options
// database, so `-eps_type lobpcg` and friends select solvers at run time. It also sets
// LAPACK to one thread unless the environment says otherwise (stability/blas_threads.hpp).
// No PETSc type appears in this header.
#include <string>
#include <vector>

namespace cytoquake::stability {

class SlepcSession {
 public:
  /// `petsc_args`: PETSc/SLEPc options such as {"-eps_type", "krylovschur"}.
  explicit SlepcSession(const std::vector<std::string>& petsc_args = {});
  ~SlepcSession();
  SlepcSession(const SlepcSession&) = delete;
  SlepcSession& operator=(const SlepcSession&) = delete;

  static bool active();
  int rank() const;
  int size() const;
  /// Collective: every process passes its strings; process 0 receives all of them, ordered
  /// by rank (others get an empty vector). For results computed on different processes.
  std::vector<std::string> gather(const std::vector<std::string>& mine) const;

 private:
  /// The option names the user gave (without the leading '-'): those that no solver used are
  /// reported as a warning when the session ends.
  std::vector<std::string> user_options_;
};

}  // namespace cytoquake::stability

#include "stability/slepc_session.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>

#include <slepcsys.h>

#include <stdexcept>

#include "stability/blas_threads.hpp"
#include "stability/petsc_error.hpp"

namespace cytoquake::stability {

namespace {
bool g_active = false;
}

SlepcSession::SlepcSession(const std::vector<std::string>& petsc_args) {
  if (g_active) throw std::logic_error("SlepcSession: SLEPc is already initialised in this process");
  // PETSc keeps pointers into argv for the life of the program.
  static std::vector<std::string> storage;
  static std::vector<char*> argv;
  storage.assign(1, "cytoquake");
  storage.insert(storage.end(), petsc_args.begin(), petsc_args.end());
  argv.clear();
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  for (const auto& a : petsc_args)
    if (a.size() > 1 && a[0] == '-' && !(a[1] >= '0' && a[1] <= '9') && a[1] != '.') user_options_.push_back(a.substr(1));
  int argc = static_cast<int>(storage.size());
  char** pargv = argv.data();
  throw_on_error(SlepcInitialize(&argc, &pargv, nullptr, nullptr), "SlepcInitialize");
  g_active = true;
  // Errors come back as codes and become SolverError with PETSc's message (petsc_error.cpp);
  // PETSc's own handler would print a traceback for every error a caller handles, such as a
  // solver that fails in a cross-check.
  throw_on_error(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr), "PetscPushErrorHandler");
  // Results independent of the machine's cores and of the number of processes.
  use_reproducible_blas_threads();
  // Spectrum slicing needs exact inertia from MUMPS, which in parallel requires the root
  // front factored without ScaLAPACK (ICNTL(13) = 1); a user's own value wins.
  // (The spectral transform's solver reads its options with the prefix "st_".)
  for (const char* name : {"-mat_mumps_icntl_13", "-st_mat_mumps_icntl_13"}) {
    PetscBool set = PETSC_FALSE;
    throw_on_error(PetscOptionsHasName(nullptr, nullptr, name, &set), "PetscOptionsHasName");
    if (!set) throw_on_error(PetscOptionsSetValue(nullptr, name, "1"), "PetscOptionsSetValue");
  }
}

SlepcSession::~SlepcSession() {
  // An option the user gave that no solver read is most likely a typo: say so (PETSc's
  // own -options_left report, for the user's options only; ours may go unused by design).
  PetscInt n = 0;
  char** names = nullptr;
  char** values = nullptr;
  if (rank() == 0 && PetscOptionsLeftGet(nullptr, &n, &names, &values) == 0) {
    for (PetscInt k = 0; k < n; ++k)
      for (const auto& u : user_options_)
        if (names[k] != nullptr && u == names[k])
          std::fprintf(stderr, "cytoquake: warning: PETSc option -%s was given but no solver used it\n", names[k]);
    PetscOptionsLeftRestore(nullptr, &n, &names, &values);
  }
  SlepcFinalize();
  g_active = false;
}

bool SlepcSession::active() { return g_active; }

int SlepcSession::rank() const {
  PetscMPIInt r = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &r);
  return r;
}

std::vector<std::string> SlepcSession::gather(const std::vector<std::string>& mine) const {
  // One message per process: the strings joined, each preceded by its length.
  std::string packed;
  for (const auto& m : mine) {
    const std::uint64_t n = m.size();
    packed.append(reinterpret_cast<const char*>(&n), sizeof n);
    packed += m;
  }
  const int p = size(), me = rank();
  const int len = static_cast<int>(packed.size());
  std::vector<int> lens(static_cast<std::size_t>(p)), offsets(static_cast<std::size_t>(p), 0);
  MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, PETSC_COMM_WORLD);
  std::string all;
  if (me == 0) {
    for (int r = 1; r < p; ++r) offsets[r] = offsets[r - 1] + lens[r - 1];
    all.resize(static_cast<std::size_t>(offsets[p - 1] + lens[p - 1]));
  }
  MPI_Gatherv(packed.data(), len, MPI_CHAR, all.data(), lens.data(), offsets.data(), MPI_CHAR, 0, PETSC_COMM_WORLD);
  std::vector<std::string> out;
  for (std::size_t pos = 0; me == 0 && pos < all.size();) {
    std::uint64_t n = 0;
    std::memcpy(&n, all.data() + pos, sizeof n);
    pos += sizeof n;
    out.push_back(all.substr(pos, n));
    pos += n;
  }
  return out;
}

int SlepcSession::size() const {
  PetscMPIInt s = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &s);
  return s;
}

}  // namespace cytoquake::stability

#include "stability/slepc_session.hpp"

#include <slepcsys.h>

#include <stdexcept>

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
  int argc = static_cast<int>(storage.size());
  char** pargv = argv.data();
  throw_on_error(SlepcInitialize(&argc, &pargv, nullptr, nullptr), "SlepcInitialize");
  g_active = true;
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
  SlepcFinalize();
  g_active = false;
}

bool SlepcSession::active() { return g_active; }

int SlepcSession::rank() const {
  PetscMPIInt r = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &r);
  return r;
}

int SlepcSession::size() const {
  PetscMPIInt s = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &s);
  return s;
}

}  // namespace cytoquake::stability

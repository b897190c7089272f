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
  finish_sends();
  SlepcFinalize();
  g_active = false;
}

bool SlepcSession::active() { return g_active; }

int SlepcSession::rank() const {
  PetscMPIInt r = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &r);
  return r;
}

struct SlepcSession::Pending {
  std::string message;  // item number, then the text
  MPI_Request request = MPI_REQUEST_NULL;
};

namespace {
constexpr int kResultTag = 7;
constexpr int kWorkTag = 8;

void unpack(const std::string& message, std::uint64_t& item, std::string& text) {
  std::memcpy(&item, message.data(), sizeof item);
  text = message.substr(sizeof item);
}

std::string take_message(const MPI_Status& status, int tag = kResultTag) {
  int len = 0;
  MPI_Get_count(&status, MPI_CHAR, &len);
  std::string message(static_cast<std::size_t>(len), '\0');
  MPI_Recv(message.data(), len, MPI_CHAR, status.MPI_SOURCE, tag, PETSC_COMM_WORLD, MPI_STATUS_IGNORE);
  return message;
}
}  // namespace

void SlepcSession::post(int to, int tag, std::uint64_t item, std::string text) {
  // Release the sends that have completed, so that a long stream keeps only those in flight.
  std::erase_if(sends_, [](const std::shared_ptr<Pending>& p) {
    int done = 0;
    MPI_Test(&p->request, &done, MPI_STATUS_IGNORE);
    return done != 0;
  });
  auto p = std::make_shared<Pending>();
  p->message.assign(reinterpret_cast<const char*>(&item), sizeof item);
  p->message += text;
  MPI_Isend(p->message.data(), static_cast<int>(p->message.size()), MPI_CHAR, to, tag, PETSC_COMM_WORLD, &p->request);
  sends_.push_back(std::move(p));
}

void SlepcSession::send(std::uint64_t item, std::string text) { post(0, kResultTag, item, std::move(text)); }

void SlepcSession::send_work(int to, std::uint64_t item, std::string text) {
  post(to, kWorkTag, item, std::move(text));
}

void SlepcSession::receive_work(std::uint64_t& item, std::string& text) const {
  MPI_Status status;
  MPI_Probe(0, kWorkTag, PETSC_COMM_WORLD, &status);
  unpack(take_message(status, kWorkTag), item, text);
}

bool SlepcSession::poll(std::uint64_t& item, std::string& text) const {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(MPI_ANY_SOURCE, kResultTag, PETSC_COMM_WORLD, &flag, &status);
  if (!flag) return false;
  unpack(take_message(status), item, text);
  return true;
}

void SlepcSession::receive(std::uint64_t& item, std::string& text) const {
  MPI_Status status;
  MPI_Probe(MPI_ANY_SOURCE, kResultTag, PETSC_COMM_WORLD, &status);
  unpack(take_message(status), item, text);
}

void SlepcSession::finish_sends() {
  for (auto& p : sends_) MPI_Wait(&p->request, MPI_STATUS_IGNORE);
  sends_.clear();
}

int SlepcSession::size() const {
  PetscMPIInt s = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &s);
  return s;
}

}  // namespace cytoquake::stability

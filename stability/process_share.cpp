#include "stability/process_share.hpp"

#include <petscsys.h>

#include <algorithm>
#include <numeric>

#include "stability/slepc_session.hpp"

namespace cytoquake::stability {

int process_count() {
  if (!SlepcSession::active()) return 1;
  PetscMPIInt n = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &n);
  return n;
}

int process_rank() {
  if (!SlepcSession::active()) return 0;
  PetscMPIInt r = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &r);
  return r;
}

std::vector<int> share_by_cost(const std::vector<double>& costs, int processes) {
  std::vector<std::size_t> order(costs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return costs[a] > costs[b]; });
  std::vector<double> load(static_cast<std::size_t>(std::max(processes, 1)), 0.0);
  std::vector<int> owner(costs.size(), 0);
  for (const std::size_t k : order) {
    const auto least = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    owner[k] = static_cast<int>(least);
    load[least] += costs[k];
  }
  return owner;
}

namespace {

template <class T>
void broadcast_vector(std::vector<T>& v, MPI_Datatype type, int root) {
  std::uint64_t n = v.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, root, PETSC_COMM_WORLD);
  v.resize(n);
  // In pieces: MPI counts are ints.
  constexpr std::uint64_t kPiece = 1u << 30;
  for (std::uint64_t at = 0; at < n; at += kPiece)
    MPI_Bcast(v.data() + at, static_cast<int>(std::min(kPiece, n - at)), type, root, PETSC_COMM_WORLD);
}

}  // namespace

void broadcast(ComponentResult& r, int root) {
  Spectrum& s = r.spectrum;
  std::vector<std::int64_t> ints{s.requested, s.converged, r.solved ? 1 : 0};
  broadcast_vector(ints, MPI_INT64_T, root);
  s.requested = ints[0];
  s.converged = ints[1];
  r.solved = ints[2] != 0;
  broadcast_vector(s.eigenvalues, MPI_DOUBLE, root);
  broadcast_vector(s.residuals, MPI_DOUBLE, root);
  broadcast_vector(s.ipr, MPI_DOUBLE, root);
  broadcast_vector(s.vectors, MPI_DOUBLE, root);
  broadcast_vector(r.counts, MPI_INT64_T, root);
  std::vector<double> below{r.below_spectrum};
  broadcast_vector(below, MPI_DOUBLE, root);
  r.below_spectrum = below[0];
  std::vector<char> name(s.solver.begin(), s.solver.end());
  broadcast_vector(name, MPI_CHAR, root);
  s.solver.assign(name.begin(), name.end());
}

}  // namespace cytoquake::stability

#pragma once
// Components of one Hessian shared among the processes of an MPI run: which process solves
// which component on its own, and the results sent to every process (so that every process
// holds the same ModeSet, as with a distributed solve). No MPI type in this header.
#include <cstdint>
#include <vector>

#include "stability/symmetric_eigen.hpp"

namespace cytoquake::stability {

/// Processes of the session and this one's rank (1 and 0 without a session).
int process_count();
int process_rank();

/// Owner of each item with the given costs over `processes`: largest first, each to the
/// least loaded (ties to the lower rank). The same on every process.
std::vector<int> share_by_cost(const std::vector<double>& costs, int processes);

/// One component's result as solve_modes needs it.
struct ComponentResult {
  Spectrum spectrum;
  std::vector<std::int64_t> counts;  ///< inertia counts, if any
  double below_spectrum = 0.0;
  bool solved = false;               ///< false: nothing to solve (e.g. no eigenvalue below sigma)
};

/// Collective over the session: `r` on `root` is copied to every process.
void broadcast(ComponentResult& r, int root);

}  // namespace cytoquake::stability

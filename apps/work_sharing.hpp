#pragma once
// Independent items of work (configurations to analyse) shared among the processes of an MPI
// run, with the results collected in item order on the first process.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "stability/slepc_session.hpp"

namespace cytoquake::app {

/// Runs work(k) for the items k in [0, n). spread: item k runs on process k mod P alone
/// (each solve local to its process), and process 0 receives every result, in item order;
/// the others return nothing. Otherwise every process runs every item (all processes
/// together on each: distributed solves) and returns its own results. Collective.
std::vector<std::string> run_items(const stability::SlepcSession& session, std::size_t n, bool spread,
                                   const std::function<std::string(std::size_t)>& work);

}  // namespace cytoquake::app

#pragma once
// Independent items of work (configurations to analyse) shared among the processes of an MPI
// run, with the results collected in item order on the first process.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "stability/slepc_session.hpp"

namespace cytoquake::app {

/// Runs work(k) for the items k in [0, n) and hands each result to deliver(k, result) in item
/// order, as soon as it and every item before it are done. spread: item k runs on process
/// k mod P alone (each solve local to its process), its result goes to process 0, and only
/// process 0 delivers. Otherwise every process runs every item (all processes together on
/// each) and delivers its own results. Collective.
void run_items(stability::SlepcSession& session, std::size_t n, bool spread,
               const std::function<std::string(std::size_t)>& work,
               const std::function<void(std::size_t, const std::string&)>& deliver);

}  // namespace cytoquake::app

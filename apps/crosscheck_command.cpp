// `cytoquake crosscheck`: the smallest eigenpairs of one Hessian from several eigensolvers,
// and how far they agree.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "apps/inputs.hpp"
#include "sim/mechanics/force_field.hpp"
#include "stability/crosscheck.hpp"
#include "stability/hessian.hpp"
#include "stability/slepc_session.hpp"

namespace cytoquake::app {

using nlohmann::json;

int cmd_crosscheck(const CrosscheckOptions& o, const std::vector<std::string>& petsc_args) {
  const std::string& list = o.solvers;
  const std::int64_t nev = o.nev;
  const bool as_json = o.as_json;
  std::vector<std::string> solvers;
  for (std::size_t start = 0; start <= list.size();) {
    const auto comma = std::min(list.find(',', start), list.size());
    if (comma > start) solvers.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  if (solvers.size() < 2) throw UsageError("--solvers '" + list + "': give at least two solvers");
  const auto inputs = load_inputs(o.input, o.config, o.snapshot);
  if (inputs.size() != 1) throw UsageError("crosscheck compares solvers on one configuration (--snapshot I)");
  const auto& in = inputs.front();
  if (in.network.num_beads() == 0) throw std::runtime_error(in.label + ": the network has no beads");
  stability::SlepcSession session(petsc_args);
  const bool primary = session.rank() == 0;
  if (!primary) std::cout.setstate(std::ios::failbit);
  sim::ForceField ff(in.network, in.mechanics);
  const stability::BlockHessian h = stability::assemble_hessian(ff, in.network.positions());
  const stability::Crosscheck cc = stability::crosscheck(h, nev, solvers);
  bool all_ok = true;
  for (const auto& r : cc.runs) all_ok = all_ok && r.error.empty() && r.converged == r.requested;
  if (!primary) return all_ok ? 0 : kExitNotConverged;
  if (as_json) {
    json runs = json::array(), pairs = json::array();
    for (const auto& r : cc.runs)
      runs.push_back({{"name", r.name},
                      {"solver", r.solver},
                      {"requested", r.requested},
                      {"converged", r.converged},
                      {"worst_residual", r.worst_residual},
                      {"seconds", r.seconds},
                      {"eigenvalues", r.eigenvalues},
                      {"error", r.error}});
    for (const auto& p : cc.pairs)
      pairs.push_back({{"a", cc.runs[p.a].name},
                       {"b", cc.runs[p.b].name},
                       {"compared", p.compared},
                       {"max_abs_diff_pN_per_nm", p.max_abs_diff},
                       {"max_rel_diff", p.max_rel_diff}});
    std::cout << json{{"dofs", h.dofs()}, {"nev", nev}, {"runs", runs}, {"pairs", pairs}}.dump() << "\n";
  } else {
    std::cout << in.label << ": " << h.dofs() << " dofs, the " << nev << " smallest eigenpairs\n";
    std::printf("  %-12s %-34s %9s %12s %10s\n", "solver", "ran", "converged", "worst resid", "time (s)");
    for (const auto& r : cc.runs) {
      if (!r.error.empty()) {
        std::printf("  %-12s failed: %s\n", r.name.c_str(), r.error.c_str());
        continue;
      }
      std::printf("  %-12s %-34s %4lld/%-4lld %12.3e %10.3f\n", r.name.c_str(), r.solver.c_str(),
                  static_cast<long long>(r.converged), static_cast<long long>(r.requested), r.worst_residual,
                  r.seconds);
    }
    std::printf("  %-12s %-12s %8s %16s %14s\n", "solver a", "solver b", "compared", "max |dlambda|", "relative");
    for (const auto& p : cc.pairs)
      std::printf("  %-12s %-12s %8zu %16.3e %14.3e\n", cc.runs[p.a].name.c_str(), cc.runs[p.b].name.c_str(),
                  p.compared, p.max_abs_diff, p.max_rel_diff);
  }
  return all_ok ? 0 : kExitNotConverged;
}

}  // namespace cytoquake::app

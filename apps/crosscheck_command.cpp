// `cytoquake crosscheck`: the smallest eigenpairs of one Hessian from several eigensolvers,
// and how far they agree.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "apps/inputs.hpp"
#include "apps/usage_error.hpp"
#include "sim/mechanics/force_field.hpp"
#include "stability/crosscheck.hpp"
#include "stability/hessian.hpp"
#include "stability/slepc_session.hpp"

namespace cytoquake::app {

using nlohmann::json;

namespace {

json number_or_null(double v) { return std::isnan(v) ? json(nullptr) : json(v); }

std::string sci_or_na(double v) {
  if (std::isnan(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

}  // namespace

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
  const auto& known = stability::crosscheck_solvers();
  for (const auto& s : solvers) {
    if (std::find(known.begin(), known.end(), s) != known.end()) continue;
    std::string names;
    for (const auto& k : known) names += (names.empty() ? "" : ", ") + k;
    throw UsageError("--solvers: unknown solver '" + s + "' (known: " + names + ")");
  }
  const auto inputs = load_inputs(o.input, o.config, o.snapshot);
  if (inputs.size() != 1) throw UsageError("crosscheck compares solvers on one configuration (--snapshot I)");
  const auto& in = inputs.front();
  if (in.network.num_beads() == 0) throw std::runtime_error(in.label + ": the network has no beads");
  stability::SlepcSession session(petsc_args);
  const bool primary = session.rank() == 0;
  if (!primary) std::cout.setstate(std::ios::failbit);
  sim::ForceField ff(in.network, in.mechanics);
  const stability::BlockHessian h = stability::assemble_hessian(ff, in.network.positions());
  // One line per solver and component as they finish (stderr, so that --json stays clean).
  const auto progress = [&](const stability::SolverRun& run, const stability::ComponentRun& c, std::size_t n) {
    if (o.quiet || !primary) return;
    std::fprintf(stderr, "crosscheck: %s, component %zu of %zu (%lld dofs): %lld/%lld converged, %.3f s%s%s\n",
                 run.name.c_str(), c.component + 1, n, static_cast<long long>(c.dofs),
                 static_cast<long long>(c.converged), static_cast<long long>(c.requested), c.seconds,
                 c.error.empty() ? "" : ", failed: ", c.error.c_str());
  };
  const stability::Crosscheck cc = stability::crosscheck(h, nev, solvers, progress);
  bool all_ok = true;
  for (const auto& r : cc.runs) all_ok = all_ok && r.error.empty() && r.converged == r.requested;
  if (!primary) return all_ok ? 0 : kExitNotConverged;
  if (as_json) {
    json runs = json::array(), pairs = json::array();
    for (const auto& r : cc.runs) {
      json comps = json::array();
      for (const auto& c : r.components)
        comps.push_back({{"component", c.component},
                         {"dofs", c.dofs},
                         {"solver", c.solver},
                         {"n_requested", c.requested},
                         {"n_converged", c.converged},
                         {"worst_residual", c.worst_residual},
                         {"seconds", c.seconds},
                         {"error", c.error}});
      runs.push_back({{"name", r.name},
                      {"solver", r.solver},
                      {"n_requested", r.requested},
                      {"n_converged", r.converged},
                      {"worst_residual", r.worst_residual},
                      {"seconds", r.seconds},
                      {"eigenvalues", r.eigenvalues},
                      {"error", r.error},
                      {"components", comps}});
    }
    for (const auto& p : cc.pairs)
      pairs.push_back({{"a", cc.runs[p.a].name},
                       {"b", cc.runs[p.b].name},
                       {"compared", p.compared},
                       {"max_abs_diff", number_or_null(p.max_abs_diff)},
                       {"max_rel_diff", number_or_null(p.max_rel_diff)}});
    std::cout << json{{"dofs", h.dofs()}, {"components", cc.num_components}, {"nev", nev}, {"runs", runs},
                      {"pairs", pairs}}
                     .dump()
              << "\n";
  } else {
    std::cout << in.label << ": " << h.dofs() << " dofs in " << cc.num_components << " connected components, the "
              << nev << " smallest eigenpairs (each solver on every component)\n";
    std::printf("  %-12s %-34s %9s %12s %10s\n", "solver", "ran", "converged", "worst resid", "time (s)");
    for (const auto& r : cc.runs) {
      if (!r.error.empty()) std::printf("  %-12s failed on %s\n", r.name.c_str(), r.error.c_str());
      std::printf("  %-12s %-34s %4lld/%-4lld %12.3e %10.3f\n", r.name.c_str(), r.solver.c_str(),
                  static_cast<long long>(r.converged), static_cast<long long>(r.requested), r.worst_residual,
                  r.seconds);
    }
    std::printf("  %-12s %-12s %8s %16s %14s\n", "solver a", "solver b", "compared", "max |dlambda|", "relative");
    for (const auto& p : cc.pairs)
      std::printf("  %-12s %-12s %8s %16s %14s\n", cc.runs[p.a].name.c_str(), cc.runs[p.b].name.c_str(),
                  p.compared ? std::to_string(p.compared).c_str() : "n/a", sci_or_na(p.max_abs_diff).c_str(),
                  sci_or_na(p.max_rel_diff).c_str());
  }
  return all_ok ? 0 : kExitNotConverged;
}

}  // namespace cytoquake::app

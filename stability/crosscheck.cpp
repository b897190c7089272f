#include "stability/crosscheck.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cytoquake::stability {

const std::vector<std::string>& crosscheck_solvers() {
  // (SLEPc's subspace iteration computes the largest eigenvalues only.)
  static const std::vector<std::string> names{"lapack", "slicing", "krylovschur", "lanczos", "arnoldi",
                                              "lobpcg",  "rqcg",    "gd",          "jd"};
  return names;
}

namespace {

// The K smallest of one component by the named solver.
Spectrum solve_component(const std::string& name, const ComponentBlock& b, std::int64_t k) {
  if (name == "lapack") {
    Spectrum s = solve_spectrum(b.dofs, b.entries, SpectrumRequest::full());
    const auto keep = static_cast<std::size_t>(k);
    if (s.eigenvalues.size() > keep) {
      s.eigenvalues.resize(keep);
      s.residuals.resize(keep);
      s.ipr.resize(keep);
    }
    s.requested = k;
    s.converged = std::min<std::int64_t>(s.converged, k);
    return s;
  }
  SpectrumRequest r = SpectrumRequest::smallest(k);
  if (name != "slicing") r.eps_type = name;
  return solve_spectrum(b.dofs, b.entries, r);
}

}  // namespace

Crosscheck crosscheck(const BlockHessian& h, std::int64_t nev, const std::vector<std::string>& solvers,
                      const CrosscheckProgress& progress) {
  const auto& known = crosscheck_solvers();
  for (const auto& name : solvers)
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument("unknown solver '" + name + "' (known: " + list + ")");
    }
  if (nev <= 0) throw std::invalid_argument("crosscheck: nev must be positive");
  const auto beads = component_beads(h);
  std::vector<ComponentBlock> blocks;
  for (const auto& b : beads) blocks.push_back(component_block(h, b));
  Crosscheck out;
  out.num_components = blocks.size();
  for (const auto& name : solvers) {
    SolverRun run;
    run.name = name;
    const auto t0 = std::chrono::steady_clock::now();
    struct Pair {
      double value, residual;
    };
    std::vector<Pair> pairs;
    for (std::size_t c = 0; c < blocks.size(); ++c) {
      const auto& b = blocks[c];
      ComponentRun cr;
      cr.component = c;
      cr.dofs = b.dofs;
      cr.requested = std::min(nev, b.dofs);
      const auto tc = std::chrono::steady_clock::now();
      try {
        const Spectrum s = solve_component(name, b, cr.requested);
        cr.solver = s.solver;
        cr.converged = std::min(s.converged, cr.requested);
        // Residuals relative to the whole matrix, as modes reports them.
        const double scale = h.frobenius > 0.0 ? std::sqrt(b.frobenius2) / h.frobenius : 1.0;
        for (std::size_t k = 0; k < s.eigenvalues.size(); ++k) {
          pairs.push_back({s.eigenvalues[k], s.residuals[k] * scale});
          cr.worst_residual = std::max(cr.worst_residual, s.residuals[k] * scale);
        }
      } catch (const std::exception& e) {
        cr.error = e.what();
        if (run.error.empty()) run.error = "component " + std::to_string(c) + " (" + std::to_string(b.dofs) +
                                           " dofs): " + e.what();
      }
      cr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tc).count();
      if (!cr.solver.empty() && run.solver.find(cr.solver) == std::string::npos)
        run.solver += (run.solver.empty() ? "" : ",") + cr.solver;
      run.requested += cr.requested;
      run.converged += cr.converged;
      run.components.push_back(cr);
      if (progress) progress(run, run.components.back(), blocks.size());
    }
    // The K smallest overall: complete only if every component delivered what it owed.
    std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.value < b.value; });
    const auto total = std::min<std::int64_t>(nev, static_cast<std::int64_t>(h.dofs()));
    if (static_cast<std::int64_t>(pairs.size()) > total) pairs.resize(static_cast<std::size_t>(total));
    const std::int64_t shortfall = run.requested - run.converged;
    run.requested = total;
    run.converged = std::max<std::int64_t>(0, std::min<std::int64_t>(static_cast<std::int64_t>(pairs.size()), total) - shortfall);
    for (const auto& p : pairs) {
      run.eigenvalues.push_back(p.value);
      run.worst_residual = std::max(run.worst_residual, p.residual);
    }
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.runs.push_back(std::move(run));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t a = 0; a < out.runs.size(); ++a)
    for (std::size_t b = a + 1; b < out.runs.size(); ++b) {
      SolverComparison c{a, b};
      const auto& ea = out.runs[a].eigenvalues;
      const auto& eb = out.runs[b].eigenvalues;
      // Only complete runs are compared: an incomplete one may list wrong neighbours.
      const auto complete = [](const SolverRun& r) { return r.error.empty() && r.converged == r.requested; };
      c.compared = complete(out.runs[a]) && complete(out.runs[b]) ? std::min(ea.size(), eb.size()) : 0;
      double scale = 0.0;
      for (std::size_t k = 0; k < c.compared; ++k) {
        c.max_abs_diff = std::max(c.max_abs_diff, std::abs(ea[k] - eb[k]));
        scale = std::max({scale, std::abs(ea[k]), std::abs(eb[k])});
      }
      c.max_rel_diff = scale > 0.0 ? c.max_abs_diff / scale : 0.0;
      if (c.compared == 0) c.max_abs_diff = c.max_rel_diff = nan;
      out.pairs.push_back(c);
    }
  return out;
}

}  // namespace cytoquake::stability

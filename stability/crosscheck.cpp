#include "stability/crosscheck.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace cytoquake::stability {

Crosscheck crosscheck(const BlockHessian& h, std::int64_t nev, const std::vector<std::string>& solvers) {
  Crosscheck out;
  for (const auto& name : solvers) {
    SolverRun run;
    run.name = name;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      ModeSet m;
      if (name == "lapack") {
        m = solve_modes(h, SpectrumRequest::full());
        const auto k =
            static_cast<std::size_t>(std::min<std::int64_t>(nev, static_cast<std::int64_t>(m.eigenvalues.size())));
        m.eigenvalues.resize(k);
        m.residuals.resize(k);
        m.requested = static_cast<std::int64_t>(k);
        m.converged = std::min<std::int64_t>(m.converged, m.requested);
      } else {
        SpectrumRequest r = SpectrumRequest::smallest(nev);
        if (name != "slicing") r.eps_type = name;
        m = solve_modes(h, r);
      }
      run.solver = m.solver;
      run.eigenvalues = m.eigenvalues;
      run.requested = m.requested;
      run.converged = m.converged;
      for (double r : m.residuals) run.worst_residual = std::max(run.worst_residual, r);
    } catch (const std::exception& e) {
      run.error = e.what();
    }
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.runs.push_back(std::move(run));
  }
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
      out.pairs.push_back(c);
    }
  return out;
}

}  // namespace cytoquake::stability

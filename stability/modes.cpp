#include "stability/modes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>

#include "stability/process_share.hpp"

namespace cytoquake::stability {

std::vector<std::vector<std::uint32_t>> component_beads(const BlockHessian& h) {
  std::size_t count = 0;
  const auto comp = connected_components(h, &count);
  std::vector<std::vector<std::uint32_t>> beads(count);
  for (std::size_t i = 0; i < h.num_beads; ++i) beads[comp[i]].push_back(static_cast<std::uint32_t>(i));
  return beads;
}

ComponentBlock component_block(const BlockHessian& h, std::span<const std::uint32_t> members) {
  // members is sorted: a bead's local index is its position there.
  auto local = [&](std::uint32_t bead) -> std::int64_t {
    const auto it = std::lower_bound(members.begin(), members.end(), bead);
    return it != members.end() && *it == bead ? it - members.begin() : -1;
  };
  ComponentBlock b;
  b.dofs = 3 * static_cast<std::int64_t>(members.size());
  for (std::size_t li = 0; li < members.size(); ++li) {
    const auto i = members[li];
    for (std::size_t k = h.row_start[i]; k < h.row_start[i + 1]; ++k) {
      const std::int64_t lj = local(h.col[k]);
      if (lj < 0)
        throw std::invalid_argument("component_block: bead " + std::to_string(i) +
                                    " couples to a bead outside the component");
      for (int mu = 0; mu < 3; ++mu)
        for (int nu = 0; nu < 3; ++nu) {
          const double v = h.blocks[9 * k + 3 * mu + nu];
          if (v == 0.0) continue;
          b.entries.push_back({3 * static_cast<std::int64_t>(li) + mu, 3 * lj + nu, v});
          b.frobenius2 += v * v;
        }
    }
  }
  return b;
}

ModeSet full_modes(const BlockHessian& h, bool keep_vectors) {
  SpectrumRequest r = SpectrumRequest::full();
  r.vectors = keep_vectors;
  return solve_modes(h, r);
}

ModeSet solve_modes(const BlockHessian& h, const SpectrumRequest& req, std::span<const double> count_below) {
  const bool keep_vectors = req.vectors;
  const auto t0 = std::chrono::steady_clock::now();
  ModeSet out;
  const auto beads = component_beads(h);
  out.num_components = beads.size();
  for (const auto& b : beads) out.component_dofs.push_back(3 * b.size());

  struct Mode {
    double value, ipr, residual;
    std::uint32_t component;
    std::size_t offset;  // into `vecs`
  };
  std::vector<Mode> modes;
  std::vector<double> vecs;
  std::int64_t shortfall = 0;
  out.below.assign(count_below.size(), 0);
  auto count_in = [&](const std::vector<double>& ascending) {
    for (std::size_t k = 0; k < count_below.size(); ++k)
      out.below[k] += std::lower_bound(ascending.begin(), ascending.end(), count_below[k]) - ascending.begin();
  };
  auto component_entries = [&](std::size_t c) { return std::move(component_block(h, beads[c]).entries); };
  auto keep = [&](std::size_t c, const Spectrum& s, double norm2) {
    // Pairs a component owed but did not deliver make the merged selection incomplete.
    shortfall += std::max<std::int64_t>(0, s.requested - s.converged);
    if (out.solver.find(s.solver) == std::string::npos) out.solver += (out.solver.empty() ? "" : ",") + s.solver;
    // Residuals relative to the whole matrix, not the block.
    const double scale = h.frobenius > 0.0 ? std::sqrt(norm2) / h.frobenius : 1.0;
    const auto n = 3 * beads[c].size();
    for (std::size_t k = 0; k < s.eigenvalues.size(); ++k) {
      modes.push_back({s.eigenvalues[k], s.ipr[k], s.residuals[k] * scale, static_cast<std::uint32_t>(c), vecs.size()});
      if (keep_vectors) {
        const double* v = &s.vectors[k * n];
        vecs.insert(vecs.end(), v, v + n);
      }
    }
  };
  auto is_dense = [&](std::int64_t n) {
    return req.kind == SpectrumRequest::Kind::Full || n <= kDenseComponentDofs ||
           (req.kind != SpectrumRequest::Kind::Interval && req.nev >= n);
  };
  // Under MPI, a component below req.distributed_dofs is solved by one process on its
  // own and its result sent to all (components shared out by cost); a larger one by all
  // processes together. Either way every process ends with the same ModeSet, and each
  // component's result is the one a serial run computes (the same solver on one process).
  const int nproc = req.local ? 1 : process_count();
  const int me = process_rank();
  auto distributed = [&](std::int64_t n, bool dense_solve) {
    const std::int64_t from =
        req.distributed_dofs > 0 ? req.distributed_dofs : (dense_solve ? kDistributedDenseDofs : kDistributedSparseDofs);
    return nproc > 1 && n >= from;
  };
  // Solves `solve(c)` for every component of `comps`: this process's own ones first, then the
  // distributed ones together, then every owner's results to all.
  auto solve_shared = [&](const std::vector<std::size_t>& comps, bool dense_solve, auto cost,
                          const std::function<ComponentResult(std::size_t, bool)>& solve) {
    std::vector<double> costs;
    for (const std::size_t c : comps) costs.push_back(cost(3.0 * static_cast<double>(beads[c].size())));
    const std::vector<int> owner = share_by_cost(costs, nproc);
    std::vector<ComponentResult> results(comps.size());
    for (std::size_t k = 0; k < comps.size(); ++k) {
      const auto n = 3 * static_cast<std::int64_t>(beads[comps[k]].size());
      if (!distributed(n, dense_solve) && (nproc == 1 || owner[k] == me)) results[k] = solve(comps[k], true);
    }
    for (std::size_t k = 0; k < comps.size(); ++k) {
      const auto n = 3 * static_cast<std::int64_t>(beads[comps[k]].size());
      if (distributed(n, dense_solve)) results[k] = solve(comps[k], false);
    }
    if (nproc > 1)
      for (std::size_t k = 0; k < comps.size(); ++k) {
        const auto n = 3 * static_cast<std::int64_t>(beads[comps[k]].size());
        if (!distributed(n, dense_solve)) broadcast(results[k], owner[k]);
      }
    return results;
  };
  // Dense components first: every eigenpair.
  std::vector<std::size_t> dense, large;
  for (std::size_t c = 0; c < out.num_components; ++c)
    (is_dense(3 * static_cast<std::int64_t>(beads[c].size())) ? dense : large).push_back(c);
  const auto dense_results = solve_shared(
      dense, true, [](double n) { return n * n * n; },
      [&](std::size_t c, bool local) {
        const auto entries = component_entries(c);
        SpectrumRequest creq = SpectrumRequest::full();
        creq.vectors = keep_vectors;
        creq.local = local || req.local || 3 * static_cast<std::int64_t>(beads[c].size()) <= kDenseComponentDofs;
        creq.degenerate_gap = req.degenerate_gap;
        ComponentResult r;
        r.spectrum = solve_spectrum(3 * static_cast<std::int64_t>(beads[c].size()), entries, creq);
        r.solved = true;
        return r;
      });
  // ||H_c||_F^2 of every component, for residuals relative to the whole matrix (every process
  // needs it, also for the components another one solved).
  std::vector<double> norms(out.num_components, 0.0);
  for (std::size_t c = 0; c < out.num_components; ++c) {
    double f2 = 0.0;
    for (auto i : beads[c])
      for (std::size_t k = h.row_start[i]; k < h.row_start[i + 1]; ++k)
        for (int e = 0; e < 9; ++e) f2 += h.blocks[9 * k + e] * h.blocks[9 * k + e];
    norms[c] = f2;
  }
  for (std::size_t k = 0; k < dense.size(); ++k) {
    count_in(dense_results[k].spectrum.eigenvalues);
    keep(dense[k], dense_results[k].spectrum, norms[dense[k]]);
  }
  // The K smallest overall lie below sigma = the K-th smallest dense eigenvalue (nudged up):
  // a large component then needs only its eigenpairs below sigma, an interval that inertia
  // counts bound and spectrum slicing fills. With many components this is most of them:
  // the K smallest are spread over many blocks, each holding a few.
  const auto K = static_cast<std::size_t>(std::max<std::int64_t>(req.nev, 0));
  std::optional<double> sigma;
  // (Not when a solver is forced, e.g. by crosscheck: then that solver must do the work.)
  if (req.kind == SpectrumRequest::Kind::Smallest && req.eps_type.empty() && !large.empty() && modes.size() >= K &&
      K > 0) {
    std::vector<double> dense_values;
    for (const auto& m : modes) dense_values.push_back(m.value);
    std::nth_element(dense_values.begin(), dense_values.begin() + static_cast<std::ptrdiff_t>(K - 1), dense_values.end());
    sigma = std::nextafter(dense_values[K - 1], INFINITY);
  }
  // One factorisation per shift; the counting shifts come after sigma.
  std::vector<double> shifts;
  if (sigma) shifts.push_back(*sigma);
  shifts.insert(shifts.end(), count_below.begin(), count_below.end());
  const std::size_t first_count = sigma ? 1 : 0;
  const auto large_results = solve_shared(
      large, false, [](double n) { return n * n; },
      [&](std::size_t c, bool local) {
        const std::int64_t n = 3 * static_cast<std::int64_t>(beads[c].size());
        const auto entries = component_entries(c);
        ComponentResult r;
        if (!shifts.empty()) {
          const InertiaProbe probe = probe_inertia(n, entries, shifts, local || req.local);
          r.counts = probe.counts;
          r.below_spectrum = probe.below_spectrum;
        }
        if (sigma) {
          if (r.counts[0] == 0) return r;
          SpectrumRequest creq = SpectrumRequest::interval(r.below_spectrum, *sigma);
          creq.vectors = keep_vectors;
          creq.local = local || req.local;
          creq.degenerate_gap = req.degenerate_gap;
          r.spectrum = solve_spectrum(n, entries, creq);
          r.solved = true;
          return r;
        }
        SpectrumRequest creq = req;
        creq.vectors = keep_vectors;
        creq.local = local || req.local;
        r.spectrum = solve_spectrum(n, entries, creq);
        r.solved = true;
        return r;
      });
  for (std::size_t k = 0; k < large.size(); ++k) {
    const ComponentResult& r = large_results[k];
    for (std::size_t j = 0; j < count_below.size(); ++j) out.below[j] += r.counts[first_count + j];
    if (r.solved) keep(large[k], r.spectrum, norms[large[k]]);
  }
  std::stable_sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) { return a.value < b.value; });
  // Select the request's part of the merged spectrum.
  switch (req.kind) {
    case SpectrumRequest::Kind::Full:
      break;
    case SpectrumRequest::Kind::Smallest:
      if (modes.size() > K) modes.resize(K);
      break;
    case SpectrumRequest::Kind::Largest:
      if (modes.size() > K) modes.erase(modes.begin(), modes.end() - static_cast<std::ptrdiff_t>(K));
      break;
    case SpectrumRequest::Kind::Target:
      if (modes.size() > K) {
        std::stable_sort(modes.begin(), modes.end(), [&](const Mode& a, const Mode& b) {
          return std::abs(a.value - req.target) < std::abs(b.value - req.target);
        });
        modes.resize(K);
        std::stable_sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) { return a.value < b.value; });
      }
      break;
    case SpectrumRequest::Kind::Interval:
      modes.erase(std::remove_if(modes.begin(), modes.end(),
                                 [&](const Mode& m) { return m.value < req.lo || m.value > req.hi; }),
                  modes.end());
      break;
  }
  const auto total = static_cast<std::int64_t>(h.dofs());
  const auto delivered = static_cast<std::int64_t>(modes.size());
  switch (req.kind) {
    case SpectrumRequest::Kind::Full:
      out.requested = total;
      break;
    case SpectrumRequest::Kind::Interval:
      out.requested = delivered + shortfall;
      break;
    default:
      out.requested = std::min<std::int64_t>(req.nev, total);
      break;
  }
  // A shortfall anywhere means the merged part may miss true eigenpairs: report it.
  out.converged = std::max<std::int64_t>(0, std::min(delivered, out.requested) - shortfall);
  const std::size_t dofs = h.dofs();
  if (keep_vectors) out.vectors.assign(dofs * modes.size(), 0.0);
  for (std::size_t m = 0; m < modes.size(); ++m) {
    out.eigenvalues.push_back(modes[m].value);
    out.ipr.push_back(modes[m].ipr);
    out.residuals.push_back(modes[m].residual);
    out.component.push_back(modes[m].component);
    if (keep_vectors) {
      const auto& members = beads[modes[m].component];
      for (std::size_t k = 0; k < members.size(); ++k)
        for (int mu = 0; mu < 3; ++mu) out.vectors[m * dofs + 3 * members[k] + mu] = vecs[modes[m].offset + 3 * k + mu];
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace cytoquake::stability

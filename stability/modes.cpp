#include "stability/modes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

namespace cytoquake::stability {

ModeSet full_modes(const BlockHessian& h, bool keep_vectors) {
  SpectrumRequest r = SpectrumRequest::full();
  r.vectors = keep_vectors;
  return solve_modes(h, r);
}

ModeSet solve_modes(const BlockHessian& h, const SpectrumRequest& req) {
  const bool keep_vectors = req.vectors;
  const auto t0 = std::chrono::steady_clock::now();
  ModeSet out;
  const auto comp = connected_components(h, &out.num_components);
  std::vector<std::vector<std::uint32_t>> beads(out.num_components);
  for (std::size_t i = 0; i < h.num_beads; ++i) beads[comp[i]].push_back(static_cast<std::uint32_t>(i));
  std::vector<std::uint32_t> local(h.num_beads);

  struct Mode {
    double value, ipr, residual;
    std::uint32_t component;
    std::size_t offset;  // into `vecs`
  };
  std::vector<Mode> modes;
  std::vector<double> vecs;
  std::int64_t shortfall = 0;
  for (std::size_t c = 0; c < out.num_components; ++c) {
    const auto& members = beads[c];
    for (std::size_t k = 0; k < members.size(); ++k) local[members[k]] = static_cast<std::uint32_t>(k);
    std::vector<MatrixEntry> entries;
    double norm2 = 0.0;
    for (auto i : members)
      for (std::size_t k = h.row_start[i]; k < h.row_start[i + 1]; ++k) {
        const auto j = h.col[k];
        for (int mu = 0; mu < 3; ++mu)
          for (int nu = 0; nu < 3; ++nu) {
            const double v = h.blocks[9 * k + 3 * mu + nu];
            if (v == 0.0) continue;
            entries.push_back(
                {3 * static_cast<std::int64_t>(local[i]) + mu, 3 * static_cast<std::int64_t>(local[j]) + nu, v});
            norm2 += v * v;
          }
      }
    const std::int64_t n = 3 * static_cast<std::int64_t>(members.size());
    const bool dense = req.kind == SpectrumRequest::Kind::Full || n <= kDenseComponentDofs ||
                       (req.kind != SpectrumRequest::Kind::Interval && req.nev >= n);
    SpectrumRequest creq = dense ? SpectrumRequest::full() : req;
    creq.vectors = keep_vectors;
    // Small components are solved by every process on its own (same result everywhere);
    // only large ones are distributed.
    creq.local = n <= kDenseComponentDofs;
    Spectrum s = solve_spectrum(n, entries, creq);
    // Pairs a component owed but did not deliver make the merged selection incomplete.
    shortfall += std::max<std::int64_t>(0, s.requested - s.converged);
    if (out.solver.find(s.solver) == std::string::npos) out.solver += (out.solver.empty() ? "" : ",") + s.solver;
    // Residuals relative to the whole matrix, not the block.
    const double scale = h.frobenius > 0.0 ? std::sqrt(norm2) / h.frobenius : 1.0;
    for (std::size_t k = 0; k < s.eigenvalues.size(); ++k) {
      modes.push_back({s.eigenvalues[k], s.ipr[k], s.residuals[k] * scale, static_cast<std::uint32_t>(c), vecs.size()});
      if (keep_vectors) {
        const double* v = &s.vectors[k * static_cast<std::size_t>(n)];
        vecs.insert(vecs.end(), v, v + n);
      }
    }
  }
  std::stable_sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) { return a.value < b.value; });
  // Select the request's part of the merged spectrum.
  const auto K = static_cast<std::size_t>(std::max<std::int64_t>(req.nev, 0));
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

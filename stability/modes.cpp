#include "stability/modes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

namespace cytoquake::stability {

ModeSet full_modes(const BlockHessian& h, bool keep_vectors) {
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
            entries.push_back({3 * static_cast<std::int64_t>(local[i]) + mu, 3 * static_cast<std::int64_t>(local[j]) + nu, v});
            norm2 += v * v;
          }
      }
    const std::int64_t n = 3 * static_cast<std::int64_t>(members.size());
    const Spectrum s = full_spectrum(n, entries, keep_vectors);
    out.requested += s.requested;
    out.converged += s.converged;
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
        for (int mu = 0; mu < 3; ++mu)
          out.vectors[m * dofs + 3 * members[k] + mu] = vecs[modes[m].offset + 3 * k + mu];
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace cytoquake::stability

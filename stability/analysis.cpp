#include "stability/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace cytoquake::stability {

SpectrumRequest default_spectrum(std::size_t dofs) {
  if (dofs <= kMaxFullSpectrumDofs) return SpectrumRequest::full();
  return SpectrumRequest::smallest(kDefaultPartialModes);
}

ConfigurationAnalysis analyze_configuration(sim::ForceField& ff, std::span<const double> x,
                                            const AnalysisOptions& opt) {
  if (ff.num_beads() == 0) throw std::invalid_argument("the network has no beads");
  ConfigurationAnalysis a;
  a.hessian = assemble_hessian(ff, x, opt.hessian);
  a.request = opt.spectrum ? *opt.spectrum : default_spectrum(a.hessian.dofs());
  a.request.vectors = opt.keep_vectors;
  a.request.local = opt.local;
  a.request.distributed_dofs = opt.distributed_dofs;
  a.noise_floor = kNoiseFloorFactor * a.hessian.antisymmetric_norm;
  // Eigenvalues closer than the Hessian's accuracy are degenerate.
  a.request.degenerate_gap = a.noise_floor;
  const double count_shifts[] = {-a.noise_floor, opt.lambda_t};
  a.modes = solve_modes(a.hessian, a.request, count_shifts);
  a.counts = classify_modes(a.modes.eigenvalues, a.modes.ipr, a.noise_floor, opt.lambda_t);
  set_exact_counts(a.counts, a.modes.below[0], a.modes.below[1], static_cast<std::int64_t>(a.hessian.dofs()));
  a.spacing_selection = opt.spacing;
  a.spacing_selection.lambda_min = std::max(a.spacing_selection.lambda_min, a.noise_floor);
  a.study_spacing = mode_spacing_statistics(a.modes.eigenvalues, a.modes.ipr, a.spacing_selection);
  a.spacing = component_spacing_statistics(a.modes.eigenvalues, a.modes.ipr, a.modes.component,
                                           a.modes.component_dofs, a.spacing_selection, opt.lambda_t,
                                           opt.component_spacing);
  const auto& ev = a.modes.eigenvalues;
  a.dos_lo = ev.empty() ? 0.0 : ev.front();
  a.dos_hi = ev.empty() ? 1.0 : std::nextafter(ev.back(), INFINITY);
  if (!(a.dos_hi > a.dos_lo)) a.dos_hi = a.dos_lo + 1.0;
  a.dos = density_histogram(ev, a.dos_lo, a.dos_hi, opt.dos_bins);
  for (double r : a.modes.residuals) a.max_residual = std::max(a.max_residual, r);
  for (double l : ev) a.max_abs_eigenvalue = std::max(a.max_abs_eigenvalue, std::abs(l));
  return a;
}

std::vector<double> displacement_by_id(std::span<const std::uint64_t> ids_a, std::span<const double> x_a,
                                       std::span<const std::uint64_t> ids_b, std::span<const double> x_b) {
  if (x_a.size() != 3 * ids_a.size() || x_b.size() != 3 * ids_b.size())
    throw std::invalid_argument("displacement_by_id: one id per bead");
  std::unordered_map<std::uint64_t, std::size_t> where;
  where.reserve(ids_b.size());
  for (std::size_t i = 0; i < ids_b.size(); ++i) where.emplace(ids_b[i], i);
  std::vector<double> d(x_a.size(), 0.0);
  for (std::size_t i = 0; i < ids_a.size(); ++i) {
    const auto it = where.find(ids_a[i]);
    if (it == where.end()) continue;  // depolymerised: counts as 0
    for (int mu = 0; mu < 3; ++mu) d[3 * i + mu] = x_b[3 * it->second + mu] - x_a[3 * i + mu];
  }
  return d;
}

bool project_to_next(const ConfigurationAnalysis& a, std::span<const std::uint64_t> ids_a,
                     std::span<const double> x_a, std::span<const std::uint64_t> ids_b, std::span<const double> x_b,
                     const AnalysisOptions& opt, MotionProjection& p) {
  const std::vector<double> d = displacement_by_id(ids_a, x_a, ids_b, x_b);
  double norm2 = 0.0;
  for (double v : d) norm2 += v * v;
  if (!(norm2 > 0.0)) return false;
  p = project_motion(d, a.hessian, a.modes.eigenvalues, a.modes.ipr, a.modes.vectors, a.noise_floor, opt.lambda_t);
  return true;
}

}  // namespace cytoquake::stability

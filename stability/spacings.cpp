#include "stability/spacings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace cytoquake::stability {

namespace {

// sup |F_empirical - F| for sorted samples.
template <class Cdf>
double ks_distance(const std::vector<double>& sorted, Cdf cdf) {
  const double n = static_cast<double>(sorted.size());
  double d = 0.0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const double f = cdf(sorted[i]);
    d = std::max({d, std::abs(static_cast<double>(i + 1) / n - f), std::abs(f - static_cast<double>(i) / n)});
  }
  return d;
}

// The distances to Poisson and Wigner-Dyson and the histogram of spacings normalised to mean
// 1 (the ratio is the caller's: it needs the raw spacings of one sequence).
void fill_distribution(SpacingStats& st, std::size_t bins, double histogram_max) {
  std::vector<double> sorted = st.spacings;
  std::sort(sorted.begin(), sorted.end());
  st.ks_poisson = ks_distance(sorted, [](double s) { return 1.0 - std::exp(-s); });
  st.ks_wigner = ks_distance(sorted, [](double s) { return 1.0 - std::exp(-std::numbers::pi * s * s / 4.0); });
  st.histogram = density_histogram(st.spacings, 0.0, histogram_max, bins);
}

// Sum and number of min(a, b) / max(a, b) over consecutive spacings (pairs of zeros skipped).
struct RatioSum {
  double sum = 0.0;
  std::size_t n = 0;
};
RatioSum ratio_sum(std::span<const double> spacings) {
  RatioSum r;
  for (std::size_t k = 0; k + 1 < spacings.size(); ++k) {
    const double a = spacings[k], b = spacings[k + 1];
    const double hi = std::max(a, b);
    if (hi > 0.0) {
      r.sum += std::min(a, b) / hi;
      ++r.n;
    }
  }
  return r;
}

SpacingStats undefined_stats(std::size_t levels, std::size_t bins, double histogram_max) {
  const double undefined = std::numeric_limits<double>::quiet_NaN();
  SpacingStats st;
  st.levels = levels;
  st.histogram_max = histogram_max;
  st.histogram.assign(bins, undefined);
  st.ks_poisson = st.ks_wigner = st.mean_ratio = undefined;
  return st;
}

std::vector<double> raw_spacings(std::span<const double> omega) {
  std::vector<double> d;
  for (std::size_t k = 0; k + 1 < omega.size(); ++k) {
    const double s = omega[k + 1] - omega[k];
    if (s < 0.0) throw std::invalid_argument("level spacings: levels are not sorted");
    d.push_back(s);
  }
  return d;
}

}  // namespace

std::vector<double> density_histogram(std::span<const double> values, double lo, double hi, std::size_t bins) {
  if (!(hi > lo) || bins == 0) throw std::invalid_argument("density_histogram: need hi > lo and bins > 0");
  std::vector<double> h(bins, 0.0);
  if (values.empty()) return h;
  const double w = (hi - lo) / static_cast<double>(bins);
  for (double v : values) {
    if (!(v >= lo && v < hi)) continue;
    const auto k = std::min(bins - 1, static_cast<std::size_t>((v - lo) / w));
    h[k] += 1.0;
  }
  for (double& c : h) c /= static_cast<double>(values.size()) * w;
  return h;
}

SpacingStats spacing_statistics(std::span<const double> omega, std::size_t bins, double histogram_max) {
  SpacingStats st = undefined_stats(omega.size(), bins, histogram_max);
  st.spacings = raw_spacings(omega);
  if (st.spacings.size() < 2) return st;  // a distribution needs two spacings
  double mean = 0.0;
  for (double s : st.spacings) mean += s;
  mean /= static_cast<double>(st.spacings.size());
  if (!(mean > 0.0)) return st;  // all levels degenerate: no scale to normalise by
  for (double& s : st.spacings) s /= mean;
  fill_distribution(st, bins, histogram_max);
  const RatioSum r = ratio_sum(st.spacings);
  if (r.n > 0) st.mean_ratio = r.sum / static_cast<double>(r.n);
  return st;
}

std::vector<double> unfold_by_local_mean(std::span<const double> spacings, std::size_t window) {
  if (window == 0) throw std::invalid_argument("unfold_by_local_mean: the window must hold at least one spacing");
  const std::size_t n = spacings.size();
  const std::size_t w = std::min(window, n);
  std::vector<double> out;
  for (std::size_t k = 0; k < n; ++k) {
    // The window centred on k, moved inside [0, n).
    const std::size_t first = std::min(k >= w / 2 ? k - w / 2 : 0, n - w);
    double mean = 0.0;
    for (std::size_t j = first; j < first + w; ++j) mean += spacings[j];
    mean /= static_cast<double>(w);
    if (mean > 0.0) out.push_back(spacings[k] / mean);
  }
  return out;
}

ComponentSpacingStats component_spacing_statistics(std::span<const double> eigenvalues, std::span<const double> ipr,
                                                   std::span<const std::uint32_t> component,
                                                   std::span<const std::size_t> component_dofs,
                                                   const SpacingSelection& sel, double lambda_t,
                                                   const ComponentSpacingOptions& opt, std::size_t bins,
                                                   double histogram_max) {
  if (eigenvalues.size() != ipr.size() || eigenvalues.size() != component.size())
    throw std::invalid_argument("component_spacing_statistics: eigenvalues, ipr and component differ in size");
  if (!(opt.floppy_fraction >= 0.0) || opt.min_levels < 3 || opt.unfolding_window == 0)
    throw std::invalid_argument(
        "component_spacing_statistics: need floppy_fraction >= 0, min_levels >= 3, unfolding_window >= 1");
  ComponentSpacingStats out;
  out.lambda_floor = std::max(sel.lambda_min, opt.floppy_fraction * lambda_t);
  std::vector<std::vector<double>> omega(component_dofs.size());
  for (std::size_t k = 0; k < eigenvalues.size(); ++k) {
    if (component[k] >= component_dofs.size())
      throw std::invalid_argument("component_spacing_statistics: mode of an unknown component");
    const double l = eigenvalues[k];
    if (l > out.lambda_floor && l < sel.lambda_max && ipr[k] > sel.ipr_min) omega[component[k]].push_back(std::sqrt(l));
  }
  // One component's statistics; adds its spacings and ratios to the pool when it qualifies.
  SpacingStats& pool = out.pooled;
  pool = undefined_stats(0, bins, histogram_max);
  RatioSum pooled_ratios;
  auto analyse = [&](std::vector<double>& levels, SpacingStats& st, bool pooled) {
    std::sort(levels.begin(), levels.end());
    st = undefined_stats(levels.size(), bins, histogram_max);
    const std::vector<double> raw = raw_spacings(levels);
    st.spacings = unfold_by_local_mean(raw, opt.unfolding_window);
    const RatioSum r = ratio_sum(raw);
    if (r.n > 0) st.mean_ratio = r.sum / static_cast<double>(r.n);
    if (st.spacings.size() >= 2) fill_distribution(st, bins, histogram_max);
    if (!pooled) return;
    ++out.pooled_components;
    pool.levels += levels.size();
    pool.spacings.insert(pool.spacings.end(), st.spacings.begin(), st.spacings.end());
    pooled_ratios.sum += r.sum;
    pooled_ratios.n += r.n;
  };
  for (std::size_t c = 0; c < component_dofs.size(); ++c) {
    if (omega[c].size() < opt.min_levels) continue;
    SpacingStats st;
    analyse(omega[c], st, true);
  }
  // The first of the components with the most dofs.
  const auto largest = std::max_element(component_dofs.begin(), component_dofs.end());
  if (largest != component_dofs.end())
    analyse(omega[static_cast<std::size_t>(largest - component_dofs.begin())], out.largest, false);
  else
    out.largest = undefined_stats(0, bins, histogram_max);
  if (pooled_ratios.n > 0) pool.mean_ratio = pooled_ratios.sum / static_cast<double>(pooled_ratios.n);
  if (pool.spacings.size() >= 2) fill_distribution(pool, bins, histogram_max);
  return out;
}

SpacingStats mode_spacing_statistics(std::span<const double> eigenvalues, std::span<const double> ipr,
                                     const SpacingSelection& sel, std::size_t bins, double histogram_max) {
  if (eigenvalues.size() != ipr.size())
    throw std::invalid_argument("mode_spacing_statistics: eigenvalues and ipr differ in size");
  std::vector<double> omega;
  for (std::size_t k = 0; k < eigenvalues.size(); ++k)
    if (eigenvalues[k] > sel.lambda_min && eigenvalues[k] < sel.lambda_max && ipr[k] > sel.ipr_min)
      omega.push_back(std::sqrt(eigenvalues[k]));
  std::sort(omega.begin(), omega.end());
  return spacing_statistics(omega, bins, histogram_max);
}

}  // namespace cytoquake::stability

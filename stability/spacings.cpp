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
  const double undefined = std::numeric_limits<double>::quiet_NaN();
  SpacingStats st;
  st.levels = omega.size();
  st.histogram_max = histogram_max;
  st.histogram.assign(bins, undefined);
  st.ks_poisson = st.ks_wigner = st.mean_ratio = undefined;
  for (std::size_t k = 0; k + 1 < omega.size(); ++k) {
    const double s = omega[k + 1] - omega[k];
    if (s < 0.0) throw std::invalid_argument("spacing_statistics: levels are not sorted");
    st.spacings.push_back(s);
  }
  if (st.spacings.size() < 2) return st;  // a distribution needs two spacings
  double mean = 0.0;
  for (double s : st.spacings) mean += s;
  mean /= static_cast<double>(st.spacings.size());
  if (!(mean > 0.0)) return st;  // all levels degenerate: no scale to normalise by
  for (double& s : st.spacings) s /= mean;
  std::vector<double> sorted = st.spacings;
  std::sort(sorted.begin(), sorted.end());
  st.ks_poisson = ks_distance(sorted, [](double s) { return 1.0 - std::exp(-s); });
  st.ks_wigner = ks_distance(sorted, [](double s) { return 1.0 - std::exp(-std::numbers::pi * s * s / 4.0); });
  double r = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k + 1 < st.spacings.size(); ++k) {
    const double a = st.spacings[k], b = st.spacings[k + 1];
    const double hi = std::max(a, b);
    if (hi > 0.0) {
      r += std::min(a, b) / hi;
      ++n;
    }
  }
  if (n > 0) st.mean_ratio = r / static_cast<double>(n);
  st.histogram = density_histogram(st.spacings, 0.0, histogram_max, bins);
  return st;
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

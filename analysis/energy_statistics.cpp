#include "analysis/energy_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "analysis/line_fit.hpp"

namespace cytoquake::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

TailReport tail_report(const std::vector<double>& x, const EnergyStatisticsOptions& o, std::mt19937_64& rng,
                       const std::string& name, std::vector<std::string>& notes) {
  TailReport r;
  r.count = x.size();
  double s = 0.0;
  for (double v : x) {
    s += v;
    if (v > o.threshold_kT) ++r.beyond_threshold;
  }
  r.mean = x.empty() ? kNaN : s / static_cast<double>(x.size());
  r.eta = non_gaussian_parameter(x);
  r.sigma = half_normal_sigma(x);
  r.eta_ci = bootstrap_interval(x, non_gaussian_parameter, o.bootstrap_resamples, rng);
  r.ccdf = empirical_ccdf(x);
  if (x.size() < o.min_fit_sample) {
    notes.push_back(name + ": " + std::to_string(x.size()) + " increments, fewer than " +
                    std::to_string(o.min_fit_sample) + ": no Weibull fit");
    r.lsq = r.mle = {kNaN, kNaN, x.size(), false};
    r.k_mle_ci = {kNaN, kNaN};
    r.weibull_line = {kNaN, kNaN, 0};
    return r;
  }
  r.lsq = fit_weibull_lsq(x);
  r.mle = fit_weibull_mle(x);
  r.weibull_line = weibull_plot_line(x, &r.weibull_ln_u, &r.weibull_q);
  r.k_mle_ci = bootstrap_interval(x, [](std::span<const double> s) { return fit_weibull_mle(s).k; },
                                  o.bootstrap_resamples, rng);
  if (!r.lsq.converged) notes.push_back(name + ": the least-squares Weibull fit did not converge");
  if (!r.mle.converged) notes.push_back(name + ": the maximum-likelihood Weibull fit did not converge");
  return r;
}

Drift energy_drift(std::span<const double> t, std::span<const double> u_kT, std::size_t windows) {
  Drift d{kNaN, kNaN, 0};
  const std::size_t n = std::min(t.size(), u_kT.size());
  const std::size_t parts = std::min(windows, n);
  if (parts < 3) return d;
  std::vector<double> mid, mean;
  std::size_t at = 0;
  for (std::size_t k = 0; k < parts; ++k) {
    const std::size_t len = n / parts + (k < n % parts ? 1 : 0);
    double st = 0.0, su = 0.0;
    for (std::size_t i = at; i < at + len; ++i) st += t[i], su += u_kT[i];
    mid.push_back(st / static_cast<double>(len));
    mean.push_back(su / static_cast<double>(len));
    at += len;
  }
  const Line l = fit_line(mid, mean);
  d.windows = parts;
  if (std::isnan(l.slope)) return d;
  double mm = 0.0, sxx = 0.0, rss = 0.0;
  for (double m : mid) mm += m;
  mm /= static_cast<double>(parts);
  for (std::size_t k = 0; k < parts; ++k) {
    sxx += (mid[k] - mm) * (mid[k] - mm);
    const double r = mean[k] - (l.slope * mid[k] + l.intercept);
    rss += r * r;
  }
  d.slope = l.slope;
  d.slope_se = std::sqrt(rss / static_cast<double>(parts - 2) / sxx);
  return d;
}

std::vector<double> coarse_grain(std::span<const double> x, std::size_t m) {
  if (m == 0) throw std::invalid_argument("coarse_grain: a window of 0 cycles");
  std::vector<double> out;
  for (std::size_t i = 0; i + m <= x.size(); i += m) {
    double s = 0.0;
    for (std::size_t j = 0; j < m; ++j) s += x[i + j];
    out.push_back(s);
  }
  return out;
}

EnergyStatistics energy_statistics(std::span<const double> t, std::span<const double> U,
                                   std::span<const double> dU, double kT, double dt,
                                   const EnergyStatisticsOptions& o) {
  const IncrementSamples s = increments_in_window(t, U, dU, kT, o.window);
  EnergyStatistics e;
  std::vector<double> all = o.coarse > 1 ? coarse_grain(s.all, o.coarse) : s.all;
  std::vector<double> release, gain;
  for (double v : all) {
    if (v < 0.0) release.push_back(-v);
    else if (v > 0.0) gain.push_back(v);
  }
  e.cycles = all.size();
  std::mt19937_64 rng(o.seed);
  e.release = tail_report(release, o, rng, "releases", e.notes);
  e.gain = tail_report(gain, o, rng, "gains", e.notes);
  double um = 0.0;
  for (double v : s.energy) um += v;
  e.u_mean_kT = s.energy.empty() ? kNaN : um / static_cast<double>(s.energy.size());
  e.drift = energy_drift(std::span<const double>(t).subspan(s.first_row, s.energy.size()), s.energy);
  e.spectrum = welch_psd(s.energy, dt, o.psd_segment);
  e.psd = fit_psd_exponent(e.spectrum, 1.0 / (4.0 * dt));
  e.variogram = semivariogram(s.energy);
  e.hausdorff = fit_hausdorff_exponent(e.variogram);
  if (std::isnan(e.psd.exponent))
    e.notes.push_back("U: too few cycles in the window for a power spectrum");
  if (std::isnan(e.hausdorff.exponent)) e.notes.push_back("U: too few cycles in the window for a semivariogram");
  return e;
}

}  // namespace cytoquake::analysis

#include "analysis/series_scaling.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "analysis/line_fit.hpp"

namespace cytoquake::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PowerLaw log_log_line(const std::vector<double>& x, const std::vector<double>& y) {
  PowerLaw p{kNaN, kNaN, kNaN, kNaN, 0};
  std::vector<double> u, v;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] > 0.0 && y[i] > 0.0 && std::isfinite(y[i])) u.push_back(std::log(x[i])), v.push_back(std::log(y[i]));
  p.points = u.size();
  const Line l = fit_line(u, v);
  if (std::isnan(l.slope)) return p;
  p.exponent = l.slope;
  p.prefactor = std::exp(l.intercept);
  p.x_min = std::exp(*std::min_element(u.begin(), u.end()));
  p.x_max = std::exp(*std::max_element(u.begin(), u.end()));
  return p;
}

}  // namespace

Spectrum welch_psd(std::span<const double> x, double dt, std::size_t segment) {
  Spectrum s;
  const std::size_t n = x.size();
  if (n < 8 || !(dt > 0.0)) return s;
  const std::size_t m = std::min(segment, n);
  const std::size_t step = m - m / 2;
  s.segment = m;
  const double fs = 1.0 / dt;
  std::vector<double> w(m);
  double w2 = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    // scipy's periodic ("DFT-even") Hann window, as welch uses it
    w[j] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(m));
    w2 += w[j] * w[j];
  }
  const std::size_t nf = m / 2 + 1;
  s.frequency.resize(nf);
  s.density.assign(nf, 0.0);
  for (std::size_t k = 0; k < nf; ++k) s.frequency[k] = static_cast<double>(k) * fs / static_cast<double>(m);
  std::unique_ptr<double, decltype(&fftw_free)> in(fftw_alloc_real(m), fftw_free);
  std::unique_ptr<fftw_complex, decltype(&fftw_free)> out(fftw_alloc_complex(nf), fftw_free);
  const fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(m), in.get(), out.get(), FFTW_ESTIMATE);
  // Linear detrend per segment: the least-squares line over j = 0..m-1.
  const double jm = 0.5 * static_cast<double>(m - 1);
  double sjj = 0.0;
  for (std::size_t j = 0; j < m; ++j) sjj += (static_cast<double>(j) - jm) * (static_cast<double>(j) - jm);
  for (std::size_t start = 0; start + m <= n; start += step) {
    double mean = 0.0, sjx = 0.0;
    for (std::size_t j = 0; j < m; ++j) mean += x[start + j];
    mean /= static_cast<double>(m);
    for (std::size_t j = 0; j < m; ++j) sjx += (static_cast<double>(j) - jm) * (x[start + j] - mean);
    const double slope = sjj > 0.0 ? sjx / sjj : 0.0;
    for (std::size_t j = 0; j < m; ++j)
      in.get()[j] = w[j] * (x[start + j] - mean - slope * (static_cast<double>(j) - jm));
    fftw_execute(plan);
    for (std::size_t k = 0; k < nf; ++k) {
      const double re = out.get()[k][0], im = out.get()[k][1];
      double p = (re * re + im * im) / (fs * w2);
      if (k != 0 && !(m % 2 == 0 && k == nf - 1)) p *= 2.0;
      s.density[k] += p;
    }
    ++s.segments;
  }
  fftw_destroy_plan(plan);
  for (auto& d : s.density) d /= static_cast<double>(s.segments);
  return s;
}

PowerLaw fit_psd_exponent(const Spectrum& s, double f_max) {
  std::vector<double> f, d;
  for (std::size_t k = 0; k < s.frequency.size(); ++k)
    if (s.frequency[k] > 0.0 && s.frequency[k] <= f_max) f.push_back(s.frequency[k]), d.push_back(s.density[k]);
  PowerLaw p = log_log_line(f, d);
  p.exponent = -p.exponent;  // PSD ~ f^-beta
  return p;
}

Semivariogram semivariogram(std::span<const double> x, std::size_t count) {
  Semivariogram g;
  const std::size_t n = x.size();
  const std::size_t top = n / 20;
  if (top < 1 || count < 1) return g;
  for (std::size_t j = 0; j < count; ++j) {
    const double e = count == 1 ? 0.0 : std::log(static_cast<double>(top)) * static_cast<double>(j) / static_cast<double>(count - 1);
    const auto lag = static_cast<std::size_t>(std::llround(std::exp(e)));
    if (lag >= 1 && (g.lag.empty() || lag != g.lag.back())) g.lag.push_back(lag);
  }
  for (const std::size_t lag : g.lag) {
    double s = 0.0;
    for (std::size_t t = 0; t + lag < n; ++t) s += (x[t + lag] - x[t]) * (x[t + lag] - x[t]);
    g.gamma.push_back(0.5 * s / static_cast<double>(n - lag));
  }
  return g;
}

PowerLaw fit_hausdorff_exponent(const Semivariogram& g) {
  std::vector<double> lag(g.lag.begin(), g.lag.end());
  PowerLaw p = log_log_line(lag, g.gamma);
  p.exponent /= 2.0;
  return p;
}

}  // namespace cytoquake::analysis

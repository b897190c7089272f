#include "analysis/tail_statistics.hpp"

#include "analysis/quantile.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace cytoquake::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// GSL's default handler aborts the process; its status codes are checked here instead.
void quiet_gsl() {
  static const bool once = [] {
    gsl_set_error_handler_off();
    return true;
  }();
  (void)once;
}

// The CCDF points the study fits: x > 0 and P > 1/n.
std::vector<CcdfPoint> fit_points(std::span<const double> x) {
  std::vector<CcdfPoint> pts;
  const double floor = 1.0 / static_cast<double>(x.size());
  for (const auto& c : empirical_ccdf(x))
    if (c.x > 0.0 && c.p > floor) pts.push_back(c);
  return pts;
}

struct LsqData {
  const std::vector<CcdfPoint>* pts;
};

// theta = (ln k, ln lambda); r_i = ln P_i + (x_i / lambda)^k.
int lsq_residuals(const gsl_vector* theta, void* data, gsl_vector* f) {
  const auto& pts = *static_cast<LsqData*>(data)->pts;
  const double k = std::exp(gsl_vector_get(theta, 0)), ln_lambda = gsl_vector_get(theta, 1);
  for (std::size_t i = 0; i < pts.size(); ++i)
    gsl_vector_set(f, i, std::log(pts[i].p) + std::exp(k * (std::log(pts[i].x) - ln_lambda)));
  return GSL_SUCCESS;
}

int lsq_jacobian(const gsl_vector* theta, void* data, gsl_matrix* J) {
  const auto& pts = *static_cast<LsqData*>(data)->pts;
  const double k = std::exp(gsl_vector_get(theta, 0)), ln_lambda = gsl_vector_get(theta, 1);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double d = std::log(pts[i].x) - ln_lambda;
    const double e = std::exp(k * d);
    gsl_matrix_set(J, i, 0, e * d * k);
    gsl_matrix_set(J, i, 1, -e * k);
  }
  return GSL_SUCCESS;
}

}  // namespace

double non_gaussian_parameter(std::span<const double> x) {
  if (x.empty()) return kNaN;
  double m2 = 0.0, m4 = 0.0;
  for (double v : x) m2 += v * v, m4 += v * v * v * v;
  m2 /= static_cast<double>(x.size());
  m4 /= static_cast<double>(x.size());
  if (!(m2 > 0.0)) return kNaN;
  return m4 / (3.0 * m2 * m2) - 1.0;
}

double half_normal_sigma(std::span<const double> x) {
  if (x.empty()) return kNaN;
  double m2 = 0.0;
  for (double v : x) m2 += v * v;
  return std::sqrt(m2 / static_cast<double>(x.size()));
}

std::vector<CcdfPoint> empirical_ccdf(std::span<const double> x) {
  std::vector<double> s(x.begin(), x.end());
  std::sort(s.begin(), s.end());
  std::vector<CcdfPoint> out(s.size());
  const auto n = static_cast<double>(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) out[i] = {s[i], (n - static_cast<double>(i)) / n};
  return out;
}

Line weibull_plot_line(std::span<const double> x, std::vector<double>* ln_u, std::vector<double>* q) {
  std::vector<double> u, v;
  if (!x.empty())
    for (const auto& c : fit_points(x)) {
      if (c.p >= 1.0) continue;
      u.push_back(std::log(c.x));
      v.push_back(std::log(-std::log(c.p)));
    }
  const Line l = fit_line(u, v);
  if (ln_u) *ln_u = u;
  if (q) *q = v;
  return l;
}

WeibullFit fit_weibull_lsq(std::span<const double> x) {
  if (x.empty()) return {kNaN, kNaN, 0, false};
  const std::vector<CcdfPoint> pts = fit_points(x);
  return fit_weibull_lsq_points(pts);
}

WeibullFit fit_weibull_lsq_points(std::span<const CcdfPoint> points) {
  quiet_gsl();
  WeibullFit fit{kNaN, kNaN, 0, false};
  std::vector<CcdfPoint> pts;
  for (const auto& c : points)
    if (c.x > 0.0 && c.p > 0.0 && c.p <= 1.0) pts.push_back(c);
  fit.points = pts.size();
  if (pts.size() < 3) return fit;
  // Start from the Weibull plot's line through the points with P < 1: slope k, intercept
  // -k ln lambda.
  std::vector<double> u, v;
  for (const auto& c : pts)
    if (c.p < 1.0) u.push_back(std::log(c.x)), v.push_back(std::log(-std::log(c.p)));
  const Line line = fit_line(u, v);
  double k0 = line.slope, ln_lambda0 = -line.intercept / line.slope;
  if (!(k0 > 0.0 && std::isfinite(ln_lambda0))) k0 = 1.0, ln_lambda0 = std::log(pts[pts.size() / 2].x);
  LsqData data{&pts};
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = lsq_residuals;
  fdf.df = lsq_jacobian;
  fdf.fvv = nullptr;
  fdf.n = pts.size();
  fdf.p = 2;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  std::unique_ptr<gsl_multifit_nlinear_workspace, decltype(&gsl_multifit_nlinear_free)> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, pts.size(), 2), gsl_multifit_nlinear_free);
  if (!w) throw std::bad_alloc();
  double start[2] = {std::log(k0), ln_lambda0};
  gsl_vector_view theta0 = gsl_vector_view_array(start, 2);
  if (gsl_multifit_nlinear_init(&theta0.vector, &fdf, w.get()) != GSL_SUCCESS) return fit;
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(200, 1e-12, 1e-12, 1e-12, nullptr, nullptr, &info, w.get());
  const gsl_vector* theta = gsl_multifit_nlinear_position(w.get());
  fit.k = std::exp(gsl_vector_get(theta, 0));
  fit.lambda = std::exp(gsl_vector_get(theta, 1));
  fit.converged = status == GSL_SUCCESS && std::isfinite(fit.k) && std::isfinite(fit.lambda);
  if (!fit.converged) fit.k = fit.lambda = kNaN;
  return fit;
}

namespace {

struct MleData {
  std::vector<double> ln_y;  // ln(x / max x) <= 0
  double mean_ln_y = 0.0;
};

// The profile likelihood equation in k: sum y^k ln y / sum y^k - 1/k - mean(ln y) = 0, with
// y = x / max x so that y^k never overflows; increasing in k.
double mle_equation(double k, void* p) {
  const auto& d = *static_cast<MleData*>(p);
  double s = 0.0, sl = 0.0;
  for (double l : d.ln_y) {
    const double e = std::exp(k * l);
    s += e;
    sl += e * l;
  }
  return sl / s - 1.0 / k - d.mean_ln_y;
}

}  // namespace

WeibullFit fit_weibull_mle(std::span<const double> x) {
  quiet_gsl();
  WeibullFit fit{kNaN, kNaN, 0, false};
  std::vector<double> pos;
  for (double v : x)
    if (v > 0.0 && std::isfinite(v)) pos.push_back(v);
  fit.points = pos.size();
  if (pos.size() < 2) return fit;
  const double top = *std::max_element(pos.begin(), pos.end());
  if (*std::min_element(pos.begin(), pos.end()) == top) return fit;  // no spread
  MleData d;
  for (double v : pos) d.ln_y.push_back(std::log(v / top));
  for (double l : d.ln_y) d.mean_ln_y += l;
  d.mean_ln_y /= static_cast<double>(pos.size());
  double lo = 1e-3, hi = 1.0;
  while (mle_equation(hi, &d) < 0.0 && hi < 1e6) hi *= 2.0;
  if (!(mle_equation(lo, &d) < 0.0 && mle_equation(hi, &d) > 0.0)) return fit;
  gsl_function fn{mle_equation, &d};
  std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> s(gsl_root_fsolver_alloc(gsl_root_fsolver_brent),
                                                                          gsl_root_fsolver_free);
  if (!s) throw std::bad_alloc();
  gsl_root_fsolver_set(s.get(), &fn, lo, hi);
  int status = GSL_CONTINUE;
  for (int it = 0; it < 200 && status == GSL_CONTINUE; ++it) {
    if (gsl_root_fsolver_iterate(s.get()) != GSL_SUCCESS) break;
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s.get()), gsl_root_fsolver_x_upper(s.get()), 0.0, 1e-12);
  }
  if (status != GSL_SUCCESS) return fit;
  const double k = gsl_root_fsolver_root(s.get());
  double m = 0.0;
  for (double l : d.ln_y) m += std::exp(k * l);
  m /= static_cast<double>(pos.size());
  fit.k = k;
  fit.lambda = top * std::pow(m, 1.0 / k);
  fit.converged = true;
  return fit;
}

Interval bootstrap_interval(std::span<const double> x, const std::function<double(std::span<const double>)>& statistic,
                            int resamples, std::mt19937_64& rng, double level) {
  Interval out{kNaN, kNaN};
  if (x.empty() || resamples < 2 || !(level > 0.0 && level < 1.0)) return out;
  std::uniform_int_distribution<std::size_t> pick(0, x.size() - 1);
  std::vector<double> resample(x.size()), stats;
  for (int r = 0; r < resamples; ++r) {
    for (auto& v : resample) v = x[pick(rng)];
    const double s = statistic(resample);
    if (std::isfinite(s)) stats.push_back(s);
  }
  if (stats.size() < 2) return out;
  std::sort(stats.begin(), stats.end());
  out.lo = sorted_quantile(stats, (1.0 - level) / 2.0);
  out.hi = sorted_quantile(stats, 1.0 - (1.0 - level) / 2.0);
  return out;
}

}  // namespace cytoquake::analysis

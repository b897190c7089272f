#include "analysis/correlates.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "analysis/quantile.hpp"

namespace cytoquake::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

std::size_t du_category(double dU_kT, double threshold_kT) {
  if (dU_kT < -threshold_kT) return 0;
  if (dU_kT < 0.0) return 1;
  if (dU_kT <= threshold_kT) return 2;
  return 3;
}

RankSumTest wilcoxon_rank_sum(std::span<const double> x, std::span<const double> y) {
  RankSumTest r;
  r.n_x = x.size();
  r.n_y = y.size();
  if (x.empty() || y.empty()) {
    r.u = r.z = r.p = kNaN;
    return r;
  }
  struct Value {
    double v;
    bool from_x;
  };
  std::vector<Value> all;
  all.reserve(x.size() + y.size());
  for (double v : x) all.push_back({v, true});
  for (double v : y) all.push_back({v, false});
  std::sort(all.begin(), all.end(), [](const Value& a, const Value& b) { return a.v < b.v; });
  const double n = static_cast<double>(all.size());
  double rank_sum_x = 0.0, ties = 0.0;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j].v == all[i].v) ++j;
    const double t = static_cast<double>(j - i);
    const double mid_rank = 0.5 * (static_cast<double>(i + 1) + static_cast<double>(j));  // ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k)
      if (all[k].from_x) rank_sum_x += mid_rank;
    ties += t * t * t - t;
    i = j;
  }
  const double nx = static_cast<double>(r.n_x), ny = static_cast<double>(r.n_y);
  r.u = rank_sum_x - nx * (nx + 1.0) / 2.0;
  const double u = std::max(r.u, nx * ny - r.u);
  const double var = nx * ny / 12.0 * ((n + 1.0) - (n > 1.0 ? ties / (n * (n - 1.0)) : 0.0));
  if (!(var > 0.0)) {
    r.z = r.p = kNaN;
    return r;
  }
  r.z = (u - nx * ny / 2.0 - 0.5) / std::sqrt(var);
  r.p = std::min(1.0, 2.0 * gsl_cdf_ugaussian_Q(r.z));
  return r;
}

std::string significance_stars(double p) {
  if (std::isnan(p)) return "n/a";
  if (p < 0.001) return "***";
  if (p < 0.01) return "**";
  if (p < 0.05) return "*";
  return "-";
}

SampleSummary summarize(std::span<const double> x) {
  SampleSummary s;
  s.n = x.size();
  if (x.empty()) {
    s.mean = s.median = s.q1 = s.q3 = kNaN;
    return s;
  }
  std::vector<double> v(x.begin(), x.end());
  std::sort(v.begin(), v.end());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.median = sorted_quantile(v, 0.5);
  s.q1 = sorted_quantile(v, 0.25);
  s.q3 = sorted_quantile(v, 0.75);
  return s;
}

CorrelateReport correlate(std::span<const double> dU_kT, std::span<const double> observable,
                          const CorrelateOptions& options) {
  if (dU_kT.size() != observable.size())
    throw std::invalid_argument("correlate: " + std::to_string(dU_kT.size()) + " increments but " +
                                std::to_string(observable.size()) + " observable values");
  CorrelateReport out;
  std::array<std::vector<std::size_t>, kNumCategories> rows;
  for (std::size_t i = 0; i < dU_kT.size(); ++i) {
    if (std::isnan(observable[i]) || std::isnan(dU_kT[i])) {
      ++out.undefined;
      continue;
    }
    rows[du_category(dU_kT[i], options.threshold_kT)].push_back(i);
  }
  std::mt19937_64 rng(options.seed);
  for (std::size_t c = 0; c < kNumCategories; ++c) {
    out.cycles[c] = rows[c].size();
    std::vector<std::size_t> keep = rows[c];
    const bool middle = c == 1 || c == 2;
    if (middle && options.subsample > 0 && keep.size() > options.subsample) {
      // A uniform subset without replacement (partial Fisher-Yates), then back in row order.
      for (std::size_t k = 0; k < options.subsample; ++k) {
        std::uniform_int_distribution<std::size_t> pick(k, keep.size() - 1);
        std::swap(keep[k], keep[pick(rng)]);
      }
      keep.resize(options.subsample);
      std::sort(keep.begin(), keep.end());
    }
    for (std::size_t i : keep) out.values[c].push_back(observable[i]);
    out.summary[c] = summarize(out.values[c]);
  }
  for (std::size_t a = 0; a < kNumCategories; ++a)
    for (std::size_t b = 0; b < kNumCategories; ++b) {
      if (a == b) {
        out.tests[a][b] = RankSumTest{kNaN, kNaN, kNaN, out.values[a].size(), out.values[b].size()};
        continue;
      }
      out.tests[a][b] = wilcoxon_rank_sum(out.values[a], out.values[b]);
    }
  return out;
}

RankSize rank_size(const std::vector<std::vector<double>>& rows) {
  RankSize out;
  std::vector<std::vector<double>> sorted;
  std::size_t ranks = 0;
  for (const auto& r : rows) {
    std::vector<double> v;
    for (double x : r)
      if (!std::isnan(x)) v.push_back(x);
    std::sort(v.begin(), v.end(), std::greater<>());
    ranks = std::max(ranks, v.size());
    sorted.push_back(std::move(v));
  }
  out.mean.assign(ranks, 0.0);
  out.sd.assign(ranks, 0.0);
  out.rows.assign(ranks, 0);
  for (const auto& v : sorted)
    for (std::size_t k = 0; k < v.size(); ++k) out.mean[k] += v[k], ++out.rows[k];
  for (std::size_t k = 0; k < ranks; ++k) out.mean[k] /= static_cast<double>(out.rows[k]);
  for (const auto& v : sorted)
    for (std::size_t k = 0; k < v.size(); ++k) out.sd[k] += (v[k] - out.mean[k]) * (v[k] - out.mean[k]);
  for (std::size_t k = 0; k < ranks; ++k)
    out.sd[k] = out.rows[k] > 1 ? std::sqrt(out.sd[k] / static_cast<double>(out.rows[k] - 1)) : kNaN;
  return out;
}

}  // namespace cytoquake::analysis

#include "analysis/classification_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace cytoquake::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Cumulative true and false positives at each distinct score, from the highest down.
struct Counts {
  std::vector<double> tp, fp, threshold;
  double positives = 0, negatives = 0;
};

Counts cumulative(std::span<const double> scores, std::span<const std::uint8_t> labels) {
  if (scores.size() != labels.size())
    throw std::invalid_argument("classification metrics: " + std::to_string(scores.size()) + " scores but " +
                                std::to_string(labels.size()) + " labels");
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (double s : scores)
    if (std::isnan(s)) throw std::invalid_argument("classification metrics: a NaN score");
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
  Counts c;
  double tp = 0, fp = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    (labels[order[k]] ? tp : fp) += 1.0;
    if (k + 1 == order.size() || scores[order[k + 1]] != scores[order[k]]) {
      c.tp.push_back(tp);
      c.fp.push_back(fp);
      c.threshold.push_back(scores[order[k]]);
    }
  }
  c.positives = tp;
  c.negatives = fp;
  return c;
}

double trapezoid(const std::vector<double>& x, const std::vector<double>& y) {
  double a = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) a += (x[i] - x[i - 1]) * 0.5 * (y[i] + y[i - 1]);
  return a;
}

}  // namespace

Curve roc_curve(std::span<const double> scores, std::span<const std::uint8_t> labels) {
  const Counts c = cumulative(scores, labels);
  Curve r;
  r.x.push_back(0.0);
  r.y.push_back(0.0);
  r.thresholds.push_back(std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < c.tp.size(); ++k) {
    r.x.push_back(c.negatives > 0 ? c.fp[k] / c.negatives : kNaN);
    r.y.push_back(c.positives > 0 ? c.tp[k] / c.positives : kNaN);
    r.thresholds.push_back(c.threshold[k]);
  }
  r.area = c.positives > 0 && c.negatives > 0 ? trapezoid(r.x, r.y) : kNaN;
  return r;
}

Curve precision_recall_curve(std::span<const double> scores, std::span<const std::uint8_t> labels) {
  const Counts c = cumulative(scores, labels);
  Curve r;
  if (c.positives == 0 || c.negatives + c.positives == 0) {
    r.area = kNaN;
    return r;
  }
  // From recall 0 (precision 1, scikit-learn's end point) up to the lowest threshold.
  r.x.push_back(0.0);
  r.y.push_back(1.0);
  r.thresholds.push_back(std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < c.tp.size(); ++k) {
    r.x.push_back(c.tp[k] / c.positives);
    r.y.push_back(c.tp[k] / (c.tp[k] + c.fp[k]));
    r.thresholds.push_back(c.threshold[k]);
  }
  r.area = trapezoid(r.x, r.y);
  return r;
}

}  // namespace cytoquake::analysis

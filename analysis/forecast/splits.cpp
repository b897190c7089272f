#include "analysis/forecast/splits.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "analysis/classification_metrics.hpp"

namespace cytoquake::analysis {

namespace {

// The first k of v, uniformly without replacement (partial Fisher-Yates), then ascending; the
// rest ascending in `rest`.
std::vector<std::size_t> draw(std::vector<std::size_t> v, std::size_t k, std::mt19937_64& rng,
                              std::vector<std::size_t>* rest = nullptr) {
  k = std::min(k, v.size());
  for (std::size_t i = 0; i < k; ++i) {
    std::uniform_int_distribution<std::size_t> pick(i, v.size() - 1);
    std::swap(v[i], v[pick(rng)]);
  }
  std::vector<std::size_t> chosen(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k));
  std::sort(chosen.begin(), chosen.end());
  if (rest) {
    rest->assign(v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    std::sort(rest->begin(), rest->end());
  }
  return chosen;
}

}  // namespace

Split random_split(std::size_t n, double train_fraction, std::mt19937_64& rng) {
  if (!(train_fraction > 0.0 && train_fraction < 1.0))
    throw std::invalid_argument("random split: the training fraction " + std::to_string(train_fraction) +
                                " must be in (0, 1)");
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t{0});
  Split s;
  s.train = draw(std::move(all), static_cast<std::size_t>(std::llround(train_fraction * static_cast<double>(n))), rng,
                 &s.test);
  return s;
}

Split blocked_split(std::size_t n, std::size_t block, std::size_t blocks) {
  if (blocks < 2 || block >= blocks)
    throw std::invalid_argument("blocked split: block " + std::to_string(block) + " of " + std::to_string(blocks) +
                                " (needs blocks >= 2 and block < blocks)");
  std::size_t begin = 0;
  for (std::size_t k = 0; k < block; ++k) begin += n / blocks + (k < n % blocks ? 1 : 0);
  const std::size_t end = begin + n / blocks + (block < n % blocks ? 1 : 0);
  Split s;
  for (std::size_t i = 0; i < n; ++i) (i >= begin && i < end ? s.test : s.train).push_back(i);
  return s;
}

std::vector<std::size_t> balanced_subset(std::span<const std::size_t> subset, std::span<const std::uint8_t> labels,
                                         std::mt19937_64& rng) {
  std::vector<std::size_t> events, others;
  for (std::size_t i : subset) {
    if (i >= labels.size()) throw std::invalid_argument("balanced subset: sample " + std::to_string(i) + " has no label");
    (labels[i] ? events : others).push_back(i);
  }
  std::vector<std::size_t> out = draw(std::move(others), events.size(), rng);
  out.insert(out.end(), events.begin(), events.end());
  std::sort(out.begin(), out.end());
  return out;
}

double pr_auc_star(std::span<const double> scores, std::span<const std::uint8_t> labels) {
  const Curve pr = precision_recall_curve(scores, labels);
  std::size_t events = 0;
  for (auto l : labels) events += l ? 1 : 0;
  if (events == 0 || labels.empty()) return std::nan("");
  return pr.area - static_cast<double>(events) / static_cast<double>(labels.size());
}

}  // namespace cytoquake::analysis

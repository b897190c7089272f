#pragma once
// The train/test protocol of the reference study's forecast (SI, "Machine learning model"),
// and beyond it a time-blocked variant: random splits (the study's 2/3 - 1/3), contiguous
// blocks (a test third that lies in one stretch of time, so that neighbouring, correlated
// samples do not sit on both sides), the balanced test set of the ROC AUC (every event and as
// many randomly drawn non-events), and the PR AUC with the base rate subtracted (the study's
// AUC*). Randomness comes from an injected, seeded engine.
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace cytoquake::analysis {

struct Split {
  std::vector<std::size_t> train, test;  ///< sample indices, ascending, disjoint, covering 0..n-1
};

/// round(train_fraction n) samples drawn uniformly without replacement for training, the rest
/// for testing. Throws std::invalid_argument for a fraction outside (0, 1).
Split random_split(std::size_t n, double train_fraction, std::mt19937_64& rng);

/// The test set is block `block` of `blocks` contiguous, (nearly) equal parts of 0..n-1 (the
/// first parts take the remainder); the rest trains. Throws std::invalid_argument for
/// block >= blocks or blocks < 2.
Split blocked_split(std::size_t n, std::size_t block, std::size_t blocks);

/// Every event of `subset` and as many of its non-events drawn at random (all of them when
/// there are fewer), ascending: the balanced set of the study's ROC AUC.
std::vector<std::size_t> balanced_subset(std::span<const std::size_t> subset, std::span<const std::uint8_t> labels,
                                         std::mt19937_64& rng);

/// The area under the precision-recall curve minus the base rate (the fraction of events):
/// 0 for scores that know nothing, 1 - base rate for a perfect ranking. NaN without events.
double pr_auc_star(std::span<const double> scores, std::span<const std::uint8_t> labels);

}  // namespace cytoquake::analysis

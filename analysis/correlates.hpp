#pragma once
// Cytoquake categories and their correlates (reference study, "Statistics of dU" and Figure
// "ViolinPlots"): every cycle of a window is put in one of four categories by its increment
// dU (k_B T) against the event threshold T,
//
//   release        dU < -T          (the cytoquakes)
//   small_release  -T <= dU < 0
//   small_gain     0 <= dU <= T
//   gain           dU > T,
//
// and an observable of the same interval (displacement, motor steps, linker unbindings, dH,
// lambda_P, ...) is summarised per category and compared between every pair of categories by
// the two-sided Wilcoxon rank-sum (Mann-Whitney) test. As in the study, the two middle
// categories are drawn down at random to a subsample of about the extreme ones' size.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cytoquake::analysis {

inline constexpr std::size_t kNumCategories = 4;
inline constexpr std::array<const char*, kNumCategories> kCategoryNames{"release", "small_release", "small_gain",
                                                                        "gain"};

/// The category index (0..3 in the order above) of an increment; dU and T in k_B T.
std::size_t du_category(double dU_kT, double threshold_kT);

/// The two-sided Wilcoxon rank-sum test by its normal approximation with tie and continuity
/// corrections (scipy.stats.mannwhitneyu(method="asymptotic", use_continuity=True)):
/// U = max(U_x, U_y), z = (U - n_x n_y / 2 - 1/2) / sigma with
/// sigma^2 = n_x n_y / 12 ((n + 1) - sum_ties (t^3 - t) / (n (n - 1))), p = min(1, 2 Q(z)).
struct RankSumTest {
  double u = 0.0;  ///< U_x = R_x - n_x (n_x + 1) / 2 (the x sample's statistic)
  double z = 0.0;
  double p = 0.0;  ///< NaN for an empty sample or no spread at all (sigma = 0)
  std::size_t n_x = 0, n_y = 0;
};

RankSumTest wilcoxon_rank_sum(std::span<const double> x, std::span<const double> y);

/// The study's significance stars: "-" for p >= 0.05, "*" < 0.05, "**" < 0.01, "***" < 0.001;
/// "n/a" for NaN.
std::string significance_stars(double p);

struct SampleSummary {
  std::size_t n = 0;
  double mean = 0.0, median = 0.0, q1 = 0.0, q3 = 0.0;  ///< NaN for an empty sample
};

SampleSummary summarize(std::span<const double> x);

struct CorrelateOptions {
  double threshold_kT = 100.0;
  /// The middle categories drawn down to this many cycles each (0: every cycle).
  std::size_t subsample = 300;
  std::uint64_t seed = 1;
};

struct CorrelateReport {
  std::array<SampleSummary, kNumCategories> summary;  ///< over the tested (subsampled) values
  std::array<std::size_t, kNumCategories> cycles{};    ///< cycles of each category with a value
  std::array<std::array<RankSumTest, kNumCategories>, kNumCategories> tests;  ///< [a][b]; the diagonal NaN
  std::array<std::vector<double>, kNumCategories> values;  ///< the tested values, in row order
  std::size_t undefined = 0;  ///< rows whose observable is NaN (left out)
};

/// `dU_kT[i]` and `observable[i]` describe the same interval; rows with a NaN observable are
/// left out. The subsample keeps the rows' order. Throws std::invalid_argument for arrays of
/// different lengths.
CorrelateReport correlate(std::span<const double> dU_kT, std::span<const double> observable,
                          const CorrelateOptions& options);

/// Rank-size curves: each row's values sorted in decreasing order (NaN left out), and at each
/// rank r (from 0) the mean and sample sd (ddof 1; NaN below 2 rows) over the rows that have
/// a value of rank r.
struct RankSize {
  std::vector<double> mean, sd;
  std::vector<std::size_t> rows;  ///< rows contributing to each rank
};

RankSize rank_size(const std::vector<std::vector<double>>& rows);

}  // namespace cytoquake::analysis

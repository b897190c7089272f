#pragma once
// Statistics of one sample of increment magnitudes (releases |dU-| or gains dU+, in k_B T),
// as the reference study defines them (SI, "Statistics of dU"), and beyond it where the study's
// estimator is biased:
//
//   non-Gaussian parameter  eta = <x^4> / (3 <x^2>^2) - 1, moments about zero (0 for a
//                           half-normal sample, 1 for an exponential one);
//   half-normal sigma       sqrt(<x^2>), its maximum-likelihood value;
//   empirical CCDF          P(X >= x_(i)) = (n - i) / n for the sorted x_(0) <= ... <= x_(n-1);
//   Weibull (stretched exponential) P(X >= x) = exp(-(x / lambda)^k), fitted
//     - by unweighted nonlinear least squares on ln P over every CCDF point with x > 0 and
//       P > 1/n (the study's method; GSL's trust-region Levenberg-Marquardt), and
//     - by maximum likelihood (the profile equation in k, solved by GSL's Brent method),
//       whose bootstrap interval is honest where the LSQ fit's points are correlated;
//   Weibull plot            Q(u) = ln(-ln P(X >= u)) against ln u, its least-squares line
//                           (slope k) over the same points.
//
// Undefined results are NaN (an empty sample, one without spread), never 0.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <random>
#include <span>
#include <vector>

#include "analysis/line_fit.hpp"

namespace cytoquake::analysis {

/// <x^4> / (3 <x^2>^2) - 1 about zero; NaN for an empty sample or <x^2> = 0.
double non_gaussian_parameter(std::span<const double> x);

/// sqrt(<x^2>); NaN for an empty sample.
double half_normal_sigma(std::span<const double> x);

struct CcdfPoint {
  double x;  ///< a sample value
  double p;  ///< P(X >= x) = (n - i) / n at the sorted position i
};

/// Every sorted sample value with (n - i) / n (ties keep their positions, as the study's).
std::vector<CcdfPoint> empirical_ccdf(std::span<const double> x);

struct WeibullFit {
  double k = 0.0;           ///< shape (stretching exponent); NaN when undefined
  double lambda = 0.0;      ///< scale, in the sample's unit; NaN when undefined
  std::size_t points = 0;   ///< CCDF points (LSQ) or sample values (MLE) used
  bool converged = false;
};

/// The study's fit: NLS on ln P over the CCDF points with x > 0 and P > 1/n, started from the
/// Weibull-plot line. NaN with converged = false for fewer than 3 such points.
WeibullFit fit_weibull_lsq(std::span<const double> x);

/// The same least-squares fit on given CCDF points (x > 0, 0 < P <= 1), e.g. a pooled CCDF.
WeibullFit fit_weibull_lsq_points(std::span<const CcdfPoint> points);

/// Maximum likelihood over the positive values. NaN with converged = false for fewer than 2
/// distinct positive values.
WeibullFit fit_weibull_mle(std::span<const double> x);

/// The Weibull plot's points (ln u, ln(-ln P)) over the CCDF points with x > 0 and 1/n < P < 1
/// (ln(-ln 1) is -inf), and
/// their least-squares line (slope k, intercept -k ln lambda); NaN slope for < 2 points.
Line weibull_plot_line(std::span<const double> x, std::vector<double>* ln_u = nullptr,
                       std::vector<double>* q = nullptr);

struct Interval {
  double lo = 0.0, hi = 0.0;  ///< NaN when undefined
};

/// Percentile bootstrap interval of `statistic` at `level` (0.95: the 2.5% and 97.5%
/// quantiles of `resamples` resampled statistics, NaN values left out); `rng` is injected so
/// a seed fixes the interval.
Interval bootstrap_interval(std::span<const double> x, const std::function<double(std::span<const double>)>& statistic,
                            int resamples, std::mt19937_64& rng, double level = 0.95);

}  // namespace cytoquake::analysis

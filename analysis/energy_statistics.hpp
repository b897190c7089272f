#pragma once
// Section 1 of the statistics of a run (SI, "Statistics of dU"), on its /cycles columns: the
// increments of a window, the tail statistics of releases and gains, the counts beyond the
// event threshold, and the scaling of U(t). Every number is NaN where it is undefined; the
// reasons are in `notes`.
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "analysis/increments.hpp"
#include "analysis/series_scaling.hpp"
#include "analysis/tail_statistics.hpp"

namespace cytoquake::analysis {

struct EnergyStatisticsOptions {
  TimeWindow window;               ///< default [1000 s, end)
  double threshold_kT = 100.0;     ///< event threshold on |dU|, k_B T
  int bootstrap_resamples = 1000;  ///< for the intervals of eta and of the MLE k
  std::uint64_t seed = 1;          ///< of the bootstrap
  std::size_t coarse = 1;          ///< dU summed over consecutive windows of this many cycles
  std::size_t psd_segment = 4096;  ///< Welch segment, samples
  std::size_t min_fit_sample = 50; ///< fewer increments of one sign: its fits are NaN
};

/// The statistics of one sample (releases as |dU|, or gains), k_B T.
struct TailReport {
  std::size_t count = 0;
  double mean = 0.0;
  double eta = 0.0;
  Interval eta_ci;
  double sigma = 0.0;  ///< half-normal
  WeibullFit lsq;      ///< the study's fit
  WeibullFit mle;
  Interval k_mle_ci;
  Line weibull_line;   ///< Q(u) against ln u
  std::size_t beyond_threshold = 0;
  std::vector<CcdfPoint> ccdf;                 ///< the empirical CCDF, every sample value
  std::vector<double> weibull_ln_u, weibull_q; ///< the Weibull plot's points
};

/// The drift of U over the window: the least-squares line through the means of U in
/// `windows` consecutive parts of the window (numpy's array_split: the first parts take the
/// remainder), with its standard error, which treats the means as independent (true when U
/// decorrelates within a part). NaN for fewer than 3 parts.
struct Drift {
  double slope = 0.0;     ///< kT / s
  double slope_se = 0.0;  ///< kT / s
  std::size_t windows = 0;
};

Drift energy_drift(std::span<const double> t, std::span<const double> u_kT, std::size_t windows = 10);

struct EnergyStatistics {
  std::size_t cycles = 0;  ///< increments in the window (after coarse-graining)
  TailReport release, gain;
  PowerLaw psd;            ///< beta of U's PSD
  PowerLaw hausdorff;      ///< H_a of U's semivariogram
  Spectrum spectrum;       ///< U's Welch PSD
  Semivariogram variogram; ///< U's semivariogram
  double u_mean_kT = 0.0;
  Drift drift;
  std::vector<std::string> notes;  ///< why a value is NaN
};

/// The statistics of one sample of magnitudes x (k_B T): `name` labels its notes (fewer than
/// min_fit_sample values: no Weibull fit; a fit that did not converge). The bootstrap draws
/// from `rng`. Also for a pooled sample of several runs.
TailReport tail_report(const std::vector<double>& x, const EnergyStatisticsOptions& options, std::mt19937_64& rng,
                       const std::string& name, std::vector<std::string>& notes);

/// `kT` in pN nm; `dt` the cycle's length, s (the PSD's sampling interval).
EnergyStatistics energy_statistics(std::span<const double> t, std::span<const double> U,
                                   std::span<const double> dU, double kT, double dt,
                                   const EnergyStatisticsOptions& options);

/// Increments summed over consecutive non-overlapping windows of m (a trailing partial window
/// is dropped): the SI's coarse-graining control.
std::vector<double> coarse_grain(std::span<const double> x, std::size_t m);

}  // namespace cytoquake::analysis

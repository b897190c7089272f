#pragma once
// Scaling of the energy series U(t) over a window (SI, "Statistics of dU"): its power spectral
// density by Welch's method and the power-law exponent beta of PSD ~ f^-beta, and the
// semivariogram gamma(tau) = <(U(t + tau) - U(t))^2> / 2 with the Hausdorff exponent
// H_a = slope / 2 of ln gamma against ln tau. For a fractional Brownian motion of Hurst
// exponent H, beta = 2 H + 1 and H_a = H.
//
// Welch's method as scipy.signal.welch(x, fs, window="hann", nperseg=segment,
// detrend="linear") defines it (scaling="density"): Hann windows of
// `segment` samples (the whole series if shorter) overlapping by half, each linearly
// detrended, |FFT|^2 / (fs sum w^2) averaged over the segments, one-sided (doubled except at
// 0 and, for even segments, at the Nyquist frequency). A raw periodogram would bias beta low.
// FFTs by FFTW3.
#include <cstddef>
#include <span>
#include <vector>

namespace cytoquake::analysis {

struct Spectrum {
  std::vector<double> frequency;  ///< Hz (1/s), from 0 in steps of fs / segment
  std::vector<double> density;    ///< series unit^2 / Hz
  std::size_t segment = 0;        ///< samples per segment used
  std::size_t segments = 0;       ///< segments averaged
};

/// Welch PSD of x sampled every dt seconds. Empty for fewer than 8 samples.
Spectrum welch_psd(std::span<const double> x, double dt, std::size_t segment = 4096);

struct PowerLaw {
  double exponent = 0.0;  ///< beta of y ~ x^-beta (PSD) or the slope (semivariogram); NaN if undefined
  double prefactor = 0.0;
  double x_min = 0.0, x_max = 0.0;  ///< the fit range actually used
  std::size_t points = 0;
};

/// beta from an unweighted line fit of ln density against ln f over 0 < f <= f_max (default
/// 1 / (4 dt), the study's range).
PowerLaw fit_psd_exponent(const Spectrum& s, double f_max);

struct Semivariogram {
  std::vector<std::size_t> lag;  ///< cycles
  std::vector<double> gamma;     ///< series unit^2
};

/// gamma at `count` log-spaced integer lags from 1 to n / 20 (duplicates removed).
Semivariogram semivariogram(std::span<const double> x, std::size_t count = 20);

/// H_a = slope / 2 of ln gamma against ln lag (the returned exponent is H_a; x range in lags).
PowerLaw fit_hausdorff_exponent(const Semivariogram& g);

}  // namespace cytoquake::analysis

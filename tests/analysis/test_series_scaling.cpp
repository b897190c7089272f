// PSD and semivariogram exponents of series with known scaling: white noise (beta 0, H_a 0),
// Brownian motion (beta 2, H_a 1/2), fractional Brownian motion of Hurst exponent H made by
// circulant embedding (Davies-Harte: beta = 2 H + 1, H_a = H); the PSD's normalisation
// (Parseval: its integral is the variance); undefined cases.
#include <fftw3.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numeric>
#include <random>
#include <vector>

#include "analysis/series_scaling.hpp"

using namespace cytoquake::analysis;

namespace {

constexpr double kDt = 0.05;

std::vector<double> white_noise(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<double> x(n);
  for (auto& v : x) v = g(rng);
  return x;
}

// Fractional Gaussian noise by circulant embedding of its autocovariance
// gamma(k) = (|k+1|^2H - 2|k|^2H + |k-1|^2H) / 2, then summed into fractional Brownian motion.
std::vector<double> fbm(std::size_t n, double H, std::uint64_t seed) {
  const std::size_t m = 2 * n;
  auto gam = [H](double k) {
    return 0.5 * (std::pow(std::abs(k + 1), 2 * H) - 2 * std::pow(std::abs(k), 2 * H) + std::pow(std::abs(k - 1), 2 * H));
  };
  std::vector<std::complex<double>> c(m), lam(m), x(m);
  for (std::size_t j = 0; j <= n; ++j) c[j] = gam(static_cast<double>(j));
  for (std::size_t j = 1; j < n; ++j) c[m - j] = gam(static_cast<double>(j));
  auto fft = [m](std::vector<std::complex<double>>& in, std::vector<std::complex<double>>& out) {
    fftw_plan p = fftw_plan_dft_1d(static_cast<int>(m), reinterpret_cast<fftw_complex*>(in.data()),
                                   reinterpret_cast<fftw_complex*>(out.data()), FFTW_FORWARD, FFTW_ESTIMATE);
    fftw_execute(p);
    fftw_destroy_plan(p);
  };
  fft(c, lam);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<std::complex<double>> xi(m);
  for (std::size_t k = 0; k < m; ++k)
    xi[k] = std::sqrt(std::max(lam[k].real(), 0.0) / static_cast<double>(m)) * std::complex<double>(g(rng), g(rng));
  fft(xi, x);
  std::vector<double> out(n);
  double s = 0.0;
  for (std::size_t j = 0; j < n; ++j) out[j] = (s += x[j].real());
  return out;
}

}  // namespace

TEST(SeriesScaling, WhiteNoiseIsFlat) {
  const auto x = white_noise(1 << 16, 1);
  const Spectrum s = welch_psd(x, kDt);
  EXPECT_EQ(s.segment, 4096u);
  EXPECT_EQ(s.segments, 31u);  // 50% overlap: (65536 - 4096) / 2048 + 1
  const PowerLaw p = fit_psd_exponent(s, 1.0 / (4 * kDt));
  EXPECT_NEAR(p.exponent, 0.0, 0.05);
  EXPECT_LE(p.x_max, 1.0 / (4 * kDt));
  // Parseval: the one-sided density integrates to the variance (1).
  double integral = 0.0;
  for (std::size_t k = 0; k < s.density.size(); ++k) integral += s.density[k] * (s.frequency[1] - s.frequency[0]);
  EXPECT_NEAR(integral, 1.0, 0.03);
  EXPECT_NEAR(fit_hausdorff_exponent(semivariogram(x)).exponent, 0.0, 0.02);
}

TEST(SeriesScaling, FractionalBrownianMotionHasBetaTwoHPlusOne) {
  for (const double H : {0.3, 0.5, 0.8}) {
    SCOPED_TRACE(H);
    const auto x = fbm(1 << 16, H, 7);
    const PowerLaw beta = fit_psd_exponent(welch_psd(x, kDt), 1.0 / (4 * kDt));
    EXPECT_NEAR(beta.exponent, 2 * H + 1, 0.15);
    const Semivariogram g = semivariogram(x);
    ASSERT_FALSE(g.lag.empty());
    EXPECT_EQ(g.lag.front(), 1u);
    EXPECT_EQ(g.lag.back(), (1u << 16) / 20);
    for (std::size_t i = 1; i < g.lag.size(); ++i) EXPECT_GT(g.lag[i], g.lag[i - 1]);  // duplicates removed
    EXPECT_NEAR(fit_hausdorff_exponent(g).exponent, H, 0.05);
  }
}

TEST(SeriesScaling, ShortSeriesUseOneSegmentOrNothing) {
  const auto x = white_noise(1000, 2);
  const Spectrum s = welch_psd(x, kDt);
  EXPECT_EQ(s.segment, 1000u);
  EXPECT_EQ(s.segments, 1u);
  EXPECT_TRUE(welch_psd(std::vector<double>(5, 1.0), kDt).density.empty());
  EXPECT_TRUE(std::isnan(fit_psd_exponent(Spectrum{}, 5.0).exponent));
  EXPECT_TRUE(semivariogram(std::vector<double>(10, 1.0)).lag.empty());  // n / 20 < 1
  EXPECT_TRUE(std::isnan(fit_hausdorff_exponent(Semivariogram{}).exponent));
}

// The forecast's data: window labelling, the study's padding of spectra of different lengths,
// soft/stiff parts, IPR interleaving, lambda_min; standardisation and PCA against Eigen's
// JacobiSVD and the covariance eigenvalues; the ROC and PR curves against hand-computed cases
// (ties included) and the Mann-Whitney identity.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "analysis/classification_metrics.hpp"
#include "analysis/correlates.hpp"
#include "analysis/forecast/labels.hpp"
#include "analysis/pca.hpp"
#include "analysis/forecast/spectrum_features.hpp"

using namespace cytoquake::analysis;

TEST(ForecastInputs, LabelsMarkTheEventAndTheWindowBeforeIt) {
  const double nan = std::nan("");
  // Sample i's next increment: an event at samples 4 and 9 (release), a gain at 6.
  const std::vector<double> next{0, -5, 3, 1, -150, 20, 130, -2, 0, -100, nan};
  const auto l = forecast_labels(next, 100.0, 3, ForecastTarget::Release);
  EXPECT_EQ(l, (std::vector<std::uint8_t>{0, 1, 1, 1, 1, 0, 1, 1, 1, 1, 0}));
  const auto g = forecast_labels(next, 100.0, 3, ForecastTarget::Accumulation);
  EXPECT_EQ(g, (std::vector<std::uint8_t>{0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 0}));
  EXPECT_EQ(forecast_labels(next, 100.0, 0, ForecastTarget::Release)[3], 0);
  // A window reaching before the first sample is cut there.
  EXPECT_EQ(forecast_labels(std::vector<double>{-200, 0}, 100.0, 3, ForecastTarget::Release),
            (std::vector<std::uint8_t>{1, 0}));
  EXPECT_THROW(forecast_labels(next, 0.0, 3, ForecastTarget::Release), std::invalid_argument);
}

TEST(ForecastInputs, TheStudysPaddingAlignsSpectraOfDifferentLengths) {
  const std::vector<SampleSpectrum> s{{{-2.0, 1.0, 50.0}, {3, 4, 5}}, {{-3.0, -1.0, 0.5, 2.0, 45.0}, {6, 7, 8, 9, 10}}};
  const FeatureMatrix l = spectral_features(s, SpectralInput::Lambda, 40.0);
  ASSERT_EQ(l.cols, 5u);
  EXPECT_EQ(l.values, (std::vector<double>{-2, 0, 0, 1, 50, -3, -1, 0.5, 2, 45}));
  const FeatureMatrix li = spectral_features(s, SpectralInput::LambdaIpr, 40.0);
  ASSERT_EQ(li.cols, 10u);
  EXPECT_EQ(std::vector<double>(li.values.begin(), li.values.begin() + 10),
            (std::vector<double>{-2, 3, 0, 0, 0, 0, 1, 4, 50, 5}));
  const FeatureMatrix soft = spectral_features(s, SpectralInput::Soft, 40.0);
  EXPECT_EQ(soft.cols, 2u);
  EXPECT_EQ(soft.values, (std::vector<double>{1, 0, 0.5, 2}));
  const FeatureMatrix stiff = spectral_features(s, SpectralInput::Stiff, 40.0);
  EXPECT_EQ(stiff.values, (std::vector<double>{50, 45}));
  const FeatureMatrix lmin = spectral_features(s, SpectralInput::LambdaMin, 40.0);
  EXPECT_EQ(lmin.values, (std::vector<double>{1.0, 0.5}));
  EXPECT_THROW(spectral_features({{{2.0, 1.0}, {}}}, SpectralInput::Lambda, 40.0), std::invalid_argument);
  EXPECT_THROW(spectral_features({{{1.0, 2.0}, {1.0}}}, SpectralInput::LambdaIpr, 40.0), std::invalid_argument);
  EXPECT_EQ(spectral_input_from_string("stiff"), SpectralInput::Stiff);
  EXPECT_THROW(spectral_input_from_string("eigen"), std::invalid_argument);
}

TEST(ForecastInputs, StandardisationDropsConstantColumnsAndPcaMatchesTheSvd) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  FeatureMatrix x;
  x.rows = 200;
  x.cols = 6;
  for (std::size_t r = 0; r < x.rows; ++r) {
    const double a = n(rng), b = n(rng);
    x.values.insert(x.values.end(), {3.0 * a + 1.0, a + 0.1 * n(rng), 7.0, b, a - b + 0.2 * n(rng), 0.5 * n(rng)});
  }
  const Standardizer st = fit_standardizer(x);
  EXPECT_EQ(st.kept, (std::vector<std::size_t>{0, 1, 3, 4, 5}));  // column 2 is constant
  const FeatureMatrix z = standardize(x, st);
  for (std::size_t c = 0; c < z.cols; ++c) {
    double m = 0, v = 0;
    for (std::size_t r = 0; r < z.rows; ++r) m += z.at(r, c);
    m /= z.rows;
    for (std::size_t r = 0; r < z.rows; ++r) v += (z.at(r, c) - m) * (z.at(r, c) - m);
    EXPECT_NEAR(m, 0.0, 1e-12);
    EXPECT_NEAR(v / z.rows, 1.0, 1e-12);
  }
  const Pca p = fit_pca(z, 3);
  ASSERT_EQ(p.components, 3u);
  Eigen::MatrixXd a(z.rows, z.cols);
  for (std::size_t r = 0; r < z.rows; ++r)
    for (std::size_t c = 0; c < z.cols; ++c) a(r, c) = z.at(r, c);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinV);
  const double total = svd.singularValues().squaredNorm();
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(p.explained_variance[k], std::pow(svd.singularValues()(k), 2) / total, 1e-12);
    double dot = 0;
    for (std::size_t c = 0; c < z.cols; ++c) dot += p.axes[k * z.cols + c] * svd.matrixV()(c, k);
    EXPECT_NEAR(std::abs(dot), 1.0, 1e-10);  // the same axis up to its sign
  }
  // The components' variances are the covariance's eigenvalues, in decreasing order.
  const FeatureMatrix y = project(z, p);
  double prev = 1e300;
  for (std::size_t k = 0; k < 3; ++k) {
    double v = 0;
    for (std::size_t r = 0; r < y.rows; ++r) v += y.at(r, k) * y.at(r, k);
    EXPECT_NEAR(v / total, p.explained_variance[k], 1e-12);
    EXPECT_LT(v, prev);
    prev = v;
  }
  EXPECT_THROW(fit_standardizer(FeatureMatrix{1, 1, {std::nan("")}}), std::invalid_argument);
}

TEST(ForecastInputs, RocAndPrCurvesByHand) {
  // scikit-learn's documentation example: roc_auc_score = 0.75, and
  // auc(recall, precision) of precision_recall_curve = 0.79167.
  const std::vector<double> s{0.1, 0.4, 0.35, 0.8};
  const std::vector<std::uint8_t> y{0, 0, 1, 1};
  EXPECT_DOUBLE_EQ(roc_curve(s, y).area, 0.75);
  const Curve pr = precision_recall_curve(s, y);
  EXPECT_NEAR(pr.area, 0.5 + 0.5 * (0.5 + 2.0 / 3.0) / 2.0, 1e-15);
  EXPECT_EQ(pr.x.front(), 0.0);
  EXPECT_EQ(pr.y.front(), 1.0);
  // Ties between the classes count a half; one class absent: NaN.
  EXPECT_DOUBLE_EQ(roc_curve(std::vector<double>{1, 1, 0, 0}, std::vector<std::uint8_t>{1, 0, 1, 0}).area, 0.5);
  EXPECT_TRUE(std::isnan(roc_curve(std::vector<double>{1, 2}, std::vector<std::uint8_t>{1, 1}).area));
  EXPECT_DOUBLE_EQ(roc_curve(std::vector<double>{3, 2, 1}, std::vector<std::uint8_t>{1, 1, 0}).area, 1.0);
  EXPECT_THROW(roc_curve(std::vector<double>{1}, std::vector<std::uint8_t>{1, 0}), std::invalid_argument);
  EXPECT_THROW(roc_curve(std::vector<double>{std::nan("")}, std::vector<std::uint8_t>{1}), std::invalid_argument);
}

TEST(ForecastInputs, RocAreaIsTheMannWhitneyStatistic) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> s, pos, neg;
  std::vector<std::uint8_t> y;
  for (int k = 0; k < 500; ++k) {
    const bool p = k % 4 == 0;
    const double v = std::round(4.0 * (n(rng) + (p ? 0.8 : 0.0))) / 4.0;  // rounded: many ties
    s.push_back(v);
    y.push_back(p);
    (p ? pos : neg).push_back(v);
  }
  const RankSumTest t = wilcoxon_rank_sum(pos, neg);
  EXPECT_NEAR(roc_curve(s, y).area, t.u / (static_cast<double>(pos.size()) * neg.size()), 1e-12);
}

// The forecast's classifiers on synthetic data with known answers: labels drawn from a
// logistic model of one standardised feature (the logistic fit ranks the test samples as the
// feature does, so its ROC AUC is the feature's; the network's within 0.02 of it), labels
// independent of the inputs (AUC 0.5 +- 0.03), a separable set (AUC 1); seeded runs repeat
// bit for bit; a one-class training set is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/classification_metrics.hpp"
#include "analysis/forecast/model.hpp"
#include "analysis/forecast/splits.hpp"

using namespace cytoquake::analysis;

namespace {

struct Data {
  FeatureMatrix x;
  std::vector<std::uint8_t> y;
};

// n samples of `features` standard normal inputs; the label of sample i from
// P(event) = sigma(a + b x_0) (b = 0: independent of the inputs).
Data logistic_data(std::size_t n, std::size_t features, double a, double b, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Data d;
  d.x.rows = n;
  d.x.cols = features;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < features; ++c) d.x.values.push_back(g(rng));
    const double p = 1.0 / (1.0 + std::exp(-(a + b * d.x.at(i, 0))));
    d.y.push_back(u(rng) < p);
  }
  return d;
}

double auc_of(const std::vector<double>& scores, const Data& d, const std::vector<std::size_t>& rows) {
  std::vector<std::uint8_t> labels;
  for (std::size_t i : rows) labels.push_back(d.y[i]);
  return roc_curve(scores, labels).area;
}

std::vector<double> feature0(const Data& d, const std::vector<std::size_t>& rows) {
  std::vector<double> v;
  for (std::size_t i : rows) v.push_back(d.x.at(i, 0));
  return v;
}

}  // namespace

TEST(ForecastModel, LogisticFitRanksAsTheTrueModel) {
  const Data d = logistic_data(6000, 1, -1.5, 2.0, 1);
  std::mt19937_64 rng(2);
  const Split s = random_split(d.x.rows, 2.0 / 3.0, rng);
  const auto p = fit_and_predict(d.x, d.y, s.train, s.test, {.kind = ModelKind::Logistic});
  EXPECT_NEAR(auc_of(p, d, s.test), auc_of(feature0(d, s.test), d, s.test), 1e-12);
  for (double v : p) EXPECT_TRUE(v > 0.0 && v < 1.0);
}

TEST(ForecastModel, NetworkComesWithinTwoHundredthsOfTheTrueAuc) {
  const Data d = logistic_data(6000, 5, -1.5, 2.0, 3);
  std::mt19937_64 rng(4);
  const Split s = random_split(d.x.rows, 2.0 / 3.0, rng);
  ModelOptions o;
  o.epochs = 60;
  o.batch = 500;
  const auto p = fit_and_predict(d.x, d.y, s.train, s.test, o);
  EXPECT_NEAR(auc_of(p, d, s.test), auc_of(feature0(d, s.test), d, s.test), 0.02);
  // Seeded: the same predictions bit for bit.
  EXPECT_EQ(fit_and_predict(d.x, d.y, s.train, s.test, o), p);
}

TEST(ForecastModel, IndependentLabelsGiveHalfAndSeparableOnesOne) {
  const Data noise = logistic_data(6000, 4, -1.0, 0.0, 5);
  std::mt19937_64 rng(6);
  const Split s = random_split(noise.x.rows, 2.0 / 3.0, rng);
  ModelOptions o;
  o.epochs = 40;
  o.batch = 500;
  EXPECT_NEAR(auc_of(fit_and_predict(noise.x, noise.y, s.train, s.test, o), noise, s.test), 0.5, 0.03);
  EXPECT_NEAR(auc_of(fit_and_predict(noise.x, noise.y, s.train, s.test, {.kind = ModelKind::Logistic}), noise, s.test),
              0.5, 0.03);
  Data sep = logistic_data(3000, 1, 0.0, 0.0, 7);  // one input: the logistic score ranks by it exactly
  for (std::size_t i = 0; i < sep.x.rows; ++i) sep.y[i] = sep.x.at(i, 0) > 0.3;
  const Split t = random_split(sep.x.rows, 2.0 / 3.0, rng);
  EXPECT_DOUBLE_EQ(auc_of(fit_and_predict(sep.x, sep.y, t.train, t.test, {.kind = ModelKind::Logistic}), sep, t.test),
                   1.0);
  EXPECT_GT(auc_of(fit_and_predict(sep.x, sep.y, t.train, t.test, o), sep, t.test), 0.995);
}

TEST(ForecastModel, OneClassTrainingIsRefused) {
  Data d = logistic_data(100, 2, 0.0, 1.0, 8);
  for (auto& l : d.y) l = 0;
  std::vector<std::size_t> all(100);
  for (std::size_t i = 0; i < 100; ++i) all[i] = i;
  EXPECT_THROW(fit_and_predict(d.x, d.y, all, all, {}), std::invalid_argument);
  d.y[5] = 1;
  d.x.values[3] = std::nan("");
  EXPECT_THROW(fit_and_predict(d.x, d.y, all, all, {}), std::invalid_argument);
}

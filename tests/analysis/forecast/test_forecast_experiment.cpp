// The forecast experiment on synthetic runs with known answers: an input that carries the
// label is found (ROC AUC near 1), the same inputs with the training labels permuted are not
// (near 0.5 over many trainings), a result repeats bit for bit and moves with the seed,
// time-blocked test sets are contiguous thirds of every run, the training-only fit sees only
// training samples, and bad input is refused with the run's name. Small networks and few
// epochs keep it fast; the protocol is the same as the study's sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/forecast/experiment.hpp"
#include "analysis/forecast/input_spec.hpp"

using namespace cytoquake::analysis;

namespace {

// n samples: `cols` noise columns, of which column 0 is shifted by `signal` for events (a
// 15% base rate), and a U column that carries nothing. Standardised, every column has unit
// variance, so PCA favours none: the tests keep as many components as columns (a rotation),
// so that the signal is not discarded with a component.
ForecastRun synthetic_run(const std::string& name, std::size_t n, std::size_t cols, double signal, std::uint64_t seed,
                          double offset = 0.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::bernoulli_distribution event(0.15);
  ForecastRun r;
  r.name = name;
  r.spectral.rows = n;
  r.spectral.cols = cols;
  for (std::size_t i = 0; i < n; ++i) {
    const bool e = event(rng);
    r.labels.push_back(e);
    for (std::size_t c = 0; c < cols; ++c) r.spectral.values.push_back(offset + g(rng) + (c == 0 && e ? signal : 0.0));
    r.energy.push_back(100.0 + g(rng));
  }
  return r;
}

ExperimentOptions quick(std::size_t repeats = 3, std::size_t realisations = 2) {
  ExperimentOptions o;
  o.pca_components = 4;
  o.repeats = repeats;
  o.realisations = realisations;
  o.model.hidden = {8, 8};
  o.model.epochs = 40;
  o.model.batch = 64;
  return o;
}

}  // namespace

TEST(ForecastExperiment, FindsTheInputThatCarriesTheLabel) {
  const auto res = run_forecast_experiment({synthetic_run("a", 900, 4, 4.0, 1)}, quick());
  EXPECT_EQ(res.samples, 900u);
  EXPECT_EQ(res.evaluations.size(), 6u);
  EXPECT_EQ(res.inputs, 4u + 1u + 1u);  // components, U, bias
  EXPECT_GT(res.roc_auc, 0.95);
  EXPECT_GT(res.pr_auc_star, 0.5);
  EXPECT_NEAR(res.base_rate, static_cast<double>(res.events) / 900.0, 1e-15);
  ASSERT_EQ(res.runs.size(), 1u);
  EXPECT_EQ(res.runs[0].explained_variance.size(), 4u);
  EXPECT_GT(res.runs[0].explained_total, 0.5);
  EXPECT_LE(res.runs[0].explained_total, 1.0 + 1e-12);
  for (const auto& e : res.evaluations) {
    EXPECT_EQ(e.train_samples + e.test_samples, 900u);
    EXPECT_EQ(e.balanced_samples, 2 * e.test_events);
    EXPECT_EQ(e.scores.size(), e.test.size());
    EXPECT_FALSE(e.roc.x.empty());
    EXPECT_FALSE(e.pr.x.empty());
  }
}

TEST(ForecastExperiment, ShuffledLabelsForecastNothing) {
  ExperimentOptions o = quick(8, 2);
  const std::vector<ForecastRun> runs{synthetic_run("a", 1500, 4, 4.0, 2)};
  const auto real = run_forecast_experiment(runs, o);
  o.shuffle_labels = true;
  const auto res = run_forecast_experiment(runs, o);
  // 16 trainings on ~75 test events each: the mean AUC of chance has an sd of about 0.01-0.02.
  EXPECT_NEAR(res.roc_auc, 0.5, 0.06);
  // The trapezoidal PR area (the study's) is not 0 for scores that know nothing: tied or
  // nearly constant scores join (0, 1) to (1, base rate) in one segment. It stays far below
  // the informed one.
  EXPECT_LT(res.pr_auc_star, 0.5 * real.pr_auc_star);
}

TEST(ForecastExperiment, RepeatsBitForBitAndMovesWithTheSeed) {
  const std::vector<ForecastRun> runs{synthetic_run("a", 400, 5, 1.0, 3)};
  const auto a = run_forecast_experiment(runs, quick());
  const auto b = run_forecast_experiment(runs, quick());
  ExperimentOptions other = quick();
  other.seed = 2;
  const auto c = run_forecast_experiment(runs, other);
  ASSERT_EQ(a.evaluations.size(), b.evaluations.size());
  for (std::size_t k = 0; k < a.evaluations.size(); ++k) {
    EXPECT_EQ(a.evaluations[k].test, b.evaluations[k].test);
    EXPECT_EQ(a.evaluations[k].scores, b.evaluations[k].scores);
    EXPECT_EQ(a.evaluations[k].roc_auc, b.evaluations[k].roc_auc);
  }
  EXPECT_NE(a.evaluations[0].test, c.evaluations[0].test);
}

TEST(ForecastExperiment, BlockedSplitsTestContiguousThirdsOfEveryRun) {
  ExperimentOptions o = quick(3, 1);
  o.split = SplitKind::Blocked;
  const auto res = run_forecast_experiment({synthetic_run("a", 300, 4, 3.0, 4), synthetic_run("b", 150, 4, 3.0, 5)}, o);
  ASSERT_EQ(res.evaluations.size(), 3u);
  for (std::size_t r = 0; r < 3; ++r) {
    const auto& t = res.evaluations[r].test;
    ASSERT_EQ(t.size(), 100u + 50u);
    for (std::size_t k = 0; k < 100; ++k) EXPECT_EQ(t[k], 100 * r + k);           // run a: samples 0..299
    for (std::size_t k = 0; k < 50; ++k) EXPECT_EQ(t[100 + k], 300 + 50 * r + k);  // run b: 300..449
  }
  EXPECT_EQ(res.samples, 450u);
  EXPECT_EQ(res.events, res.runs[0].events + res.runs[1].events);
}

TEST(ForecastExperiment, RunsAreStandardisedEachOnTheirOwn) {
  // The second run's inputs sit 50 sd away. Standardised per run, one linear score serves both
  // runs, and the offset changes nothing; standardised together, run b's non-events would
  // outscore run a's events. Without PCA: per-run principal axes do not align between runs
  // (the study's protocol), which a linear model cannot undo.
  ExperimentOptions o = quick(3, 1);
  o.model.kind = ModelKind::Logistic;
  o.bias_column = false;
  o.pca_components = 0;
  const auto shifted =
      run_forecast_experiment({synthetic_run("a", 600, 4, 4.0, 6), synthetic_run("b", 600, 4, 4.0, 7, 50.0)}, o);
  const auto aligned = run_forecast_experiment({synthetic_run("a", 600, 4, 4.0, 6), synthetic_run("b", 600, 4, 4.0, 7)}, o);
  EXPECT_GT(shifted.roc_auc, 0.97);
  EXPECT_NEAR(shifted.roc_auc, aligned.roc_auc, 1e-12);
  EXPECT_TRUE(shifted.runs[1].explained_variance.empty());  // no PCA
}

TEST(ForecastExperiment, TrainingOnlyFitsReportTheMeanExplainedVariance) {
  ExperimentOptions o = quick(3, 1);
  o.fit = FitScope::TrainingSamples;
  const auto res = run_forecast_experiment({synthetic_run("a", 600, 4, 4.0, 8)}, o);
  EXPECT_GT(res.roc_auc, 0.9);
  ASSERT_EQ(res.runs[0].explained_variance.size(), 4u);
  EXPECT_GT(res.runs[0].explained_total, 0.5);
  EXPECT_LE(res.runs[0].explained_total, 1.0 + 1e-12);
  // The all-samples fit gives another explained variance (other rows were fitted).
  const auto all = run_forecast_experiment({synthetic_run("a", 600, 4, 4.0, 8)}, quick(3, 1));
  EXPECT_NE(all.runs[0].explained_total, res.runs[0].explained_total);
}

TEST(ForecastExperiment, LogisticOnUAlone) {
  ForecastRun r = synthetic_run("a", 800, 1, 0.0, 9);
  r.spectral = {};
  for (std::size_t i = 0; i < r.labels.size(); ++i) r.energy[i] += r.labels[i] ? 3.0 : 0.0;
  ExperimentOptions o = quick(3, 1);
  o.model.kind = ModelKind::Logistic;
  o.bias_column = false;
  const auto res = run_forecast_experiment({r}, o);
  EXPECT_EQ(res.inputs, 1u);
  EXPECT_GT(res.roc_auc, 0.95);
  EXPECT_TRUE(res.runs[0].explained_variance.empty());
}

TEST(ForecastExperiment, RefusesBadInputNamingTheRun) {
  auto refused = [](const std::vector<ForecastRun>& runs, const ExperimentOptions& o, const std::string& fragment) {
    try {
      run_forecast_experiment(runs, o);
      ADD_FAILURE() << "accepted; expected: " << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  ForecastRun none = synthetic_run("quiet.h5", 200, 5, 1.0, 10);
  std::fill(none.labels.begin(), none.labels.end(), 0);
  refused({none}, quick(), "0 events of 200");
  ForecastRun flat = synthetic_run("flat.h5", 200, 5, 1.0, 11);
  std::fill(flat.spectral.values.begin(), flat.spectral.values.end(), 2.0);
  refused({flat}, quick(), "flat.h5: none of the 5 spectral columns varies");
  ForecastRun shorter = synthetic_run("short.h5", 200, 5, 1.0, 12);
  shorter.energy.pop_back();
  refused({shorter}, quick(), "short.h5: 199 energies for 200 labels");
  // Three varying columns cannot give four components: another width than the first run's.
  refused({synthetic_run("a.h5", 200, 6, 1.0, 13), synthetic_run("narrow.h5", 200, 3, 1.0, 14)}, quick(),
          "narrow.h5: its inputs reduce to 5 columns, those of a.h5 to 6");
  ForecastRun nan = synthetic_run("nan.h5", 200, 5, 1.0, 15);
  nan.spectral.values[7] = std::nan("");
  refused({nan}, quick(), "nan.h5: a non-finite spectral input");
  // A training set of one class: a blocked split whose training thirds hold no event.
  ForecastRun late = synthetic_run("late.h5", 300, 5, 1.0, 16);
  for (std::size_t i = 0; i < 300; ++i) late.labels[i] = i >= 250;
  ExperimentOptions blocked = quick(3, 1);
  blocked.split = SplitKind::Blocked;
  refused({late}, blocked, "split 2: forecast model: the training set holds one class only");
}

TEST(ForecastInputSpec, ParsesTheStudysVariantsAndRefusesTheRest) {
  EXPECT_EQ(parse_forecast_inputs("lambda").name(), "lambda");
  const auto full = parse_forecast_inputs("ipr+U+lambda");
  EXPECT_EQ(full.name(), "lambda+ipr+U");
  ASSERT_EQ(full.spectral.size(), 1u);
  EXPECT_EQ(full.spectral[0], SpectralInput::LambdaIpr);
  EXPECT_TRUE(full.energy);
  EXPECT_FALSE(full.logistic_by_default());
  EXPECT_TRUE(parse_forecast_inputs("U").logistic_by_default());
  EXPECT_TRUE(parse_forecast_inputs("lambda_min").logistic_by_default());
  EXPECT_TRUE(parse_forecast_inputs("lambda_min+U").logistic_by_default());
  EXPECT_EQ(parse_forecast_inputs("soft+stiff").name(), "soft+stiff");
  for (const auto& [spec, fragment] : std::vector<std::pair<std::string, std::string>>{
           {"", "an empty part"}, {"lambda+", "an empty part"}, {"+U", "an empty part"},
           {"ipr", "'ipr' goes with 'lambda'"}, {"soft+ipr", "'ipr' goes with 'lambda'"},
           {"U+U", "'U' appears twice"}, {"eigen", "unknown input 'eigen'"}, {"u", "unknown input 'u'"}}) {
    try {
      parse_forecast_inputs(spec);
      ADD_FAILURE() << "accepted '" << spec << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << spec << ": " << e.what();
    }
  }
}

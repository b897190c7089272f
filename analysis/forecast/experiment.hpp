#pragma once
// The reference study's forecasting experiment (SI, "Machine learning model") on samples that
// are already labelled: per run, the spectral inputs standardised and reduced by PCA, U
// standardised, a bias column (for the network); the runs concatenated; `repeats` train/test
// splits, `realisations` trainings on each; the ROC AUC on the balanced test set and the PR
// AUC* on the whole test set of every training, with their mean and sample sd.
//
// Beyond the study (options): standardisation and PCA fitted on each split's training
// samples only (no information from the test samples enters the inputs), and time-blocked
// splits (each run's samples in `blocks` contiguous parts, one of them the test set), which
// keep the strongly correlated neighbours of a test sample out of the training set.
//
// Every random choice (splits, label permutation, balanced subsets, model seeds) derives from
// `seed`, so a result repeats bit for bit.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/classification_metrics.hpp"
#include "analysis/feature_matrix.hpp"
#include "analysis/forecast/model.hpp"

namespace cytoquake::analysis {

/// The samples of one run, in time order.
struct ForecastRun {
  std::string name;                   ///< for messages
  std::vector<std::uint8_t> labels;   ///< 1: event (analysis/forecast/labels.hpp)
  FeatureMatrix spectral;             ///< spectral input columns (0 columns: none)
  std::vector<double> energy;         ///< U per sample (empty: U is not an input)
};

enum class SplitKind { Random, Blocked };
enum class FitScope { AllSamples, TrainingSamples };

struct ExperimentOptions {
  std::size_t pca_components = 30;  ///< of the spectral columns per run; 0: no PCA (standardised columns)
  bool bias_column = true;          ///< a constant 1 input (the study's; the network adds it)
  SplitKind split = SplitKind::Random;
  std::size_t blocks = 3;           ///< Blocked: parts per run; repeat r tests part r mod blocks
  double train_fraction = 2.0 / 3.0;  ///< Random
  FitScope fit = FitScope::AllSamples;
  std::size_t repeats = 5, realisations = 5;
  bool shuffle_labels = false;      ///< the control: training labels permuted within the training set
  std::uint64_t seed = 1;
  ModelOptions model;               ///< its seed is derived per training
  /// Called after every training with (done, total).
  std::function<void(std::size_t, std::size_t)> progress;
};

struct Evaluation {
  std::size_t repeat = 0, realisation = 0;
  std::size_t train_samples = 0, test_samples = 0, test_events = 0, balanced_samples = 0;
  double roc_auc = 0.0, pr_auc_star = 0.0;  ///< NaN when the test set holds one class
  Curve roc, pr;                            ///< on the balanced and on the whole test set
  std::vector<std::size_t> test;            ///< sample indices (over the concatenated runs)
  std::vector<double> scores;               ///< event probability of each test sample
};

struct RunReduction {
  std::size_t samples = 0, events = 0;
  std::size_t spectral_columns = 0, varying_columns = 0;  ///< before and after dropping constant ones
  /// Explained variance of each principal component (the all-samples fit; with FitScope::
  /// TrainingSamples the mean over the splits' fits), and their sum: NaN without PCA.
  std::vector<double> explained_variance;
  double explained_total = 0.0;
};

struct ExperimentResult {
  std::size_t samples = 0, events = 0, inputs = 0;  ///< inputs: the model's columns
  double base_rate = 0.0;
  std::vector<RunReduction> runs;
  std::vector<Evaluation> evaluations;  ///< repeat-major
  double roc_auc = 0.0, roc_auc_sd = 0.0, pr_auc_star = 0.0, pr_auc_star_sd = 0.0;  ///< over evaluations
};

/// Throws std::invalid_argument naming the run for: no sample, labels and inputs of different
/// lengths, other inputs than the first run's, spectral columns that do not vary or that
/// reduce to another width than the first run's, a non-finite input, a U that does not vary;
/// for samples of one class only (a run alone may lack events); and naming the split for a
/// training set of one class.
ExperimentResult run_forecast_experiment(const std::vector<ForecastRun>& runs, const ExperimentOptions& options);

/// The entry point of the shared library that holds the experiment and its libtorch models
/// (libcytoquake_forecast_model.so), found with dlsym by `cytoquake forecast`: the experiment
/// with its exceptions turned into a status (0 done, 1 std::invalid_argument: bad input, 2 any
/// other error) and their message in `error`.
inline constexpr const char* kForecastPluginEntry = "cytoquake_forecast_experiment_v1";
using ForecastPluginEntry = int (*)(const std::vector<ForecastRun>& runs, const ExperimentOptions& options,
                                    ExperimentResult& result, std::string& error);

}  // namespace cytoquake::analysis

extern "C" int cytoquake_forecast_experiment_v1(const std::vector<cytoquake::analysis::ForecastRun>& runs,
                                                const cytoquake::analysis::ExperimentOptions& options,
                                                cytoquake::analysis::ExperimentResult& result, std::string& error);

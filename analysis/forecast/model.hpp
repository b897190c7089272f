#pragma once
// The classifiers of the reference study's forecast (SI, "Machine learning model"), trained
// with PyTorch's C++ frontend (libtorch, from Debian), in double precision, on one thread,
// seeded:
//
//   feed-forward   hidden ReLU layers (the study: three of 30 units for one run, 100 for
//                  several), two softmax outputs, categorical cross-entropy with the event
//                  samples weighted (x3) and averaged over the batch (Keras' reduction), plus
//                  l2 sum w^2 over the weight matrices (Keras' l2(0.05)), Adam, mini-batches
//                  drawn afresh every epoch;
//   logistic       one linear score, the weighted log loss plus ||w||^2 / (2 C) (scikit-learn's
//                  LogisticRegression, C = 1, the intercept unpenalised), minimised by L-BFGS
//                  over the whole training set: the study's model for U alone.
//
// No libtorch type appears here; the header is plain C++.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "analysis/feature_matrix.hpp"

namespace cytoquake::analysis {

enum class ModelKind { FeedForward, Logistic };

struct ModelOptions {
  ModelKind kind = ModelKind::FeedForward;
  std::vector<std::int64_t> hidden{30, 30, 30};  ///< units per hidden layer
  double l2 = 0.05;                  ///< feed-forward: penalty on the weight matrices
  double learning_rate = 1e-3;       ///< Adam
  std::int64_t epochs = 400;
  std::int64_t batch = 1000;         ///< samples per mini-batch
  double event_weight = 3.0;         ///< loss weight of an event sample (non-events 1)
  double logistic_c = 1.0;           ///< logistic: inverse penalty strength
  std::uint64_t seed = 1;            ///< initial weights and batch order
};

/// Trains on the rows `train` of x (labels y: 1 event) and returns the event probability of
/// each row of `predict`, in that order. Throws std::invalid_argument for a training set with
/// one class only, indices out of range, or non-finite inputs.
std::vector<double> fit_and_predict(const FeatureMatrix& x, std::span<const std::uint8_t> y,
                                    std::span<const std::size_t> train, std::span<const std::size_t> predict,
                                    const ModelOptions& options);

}  // namespace cytoquake::analysis

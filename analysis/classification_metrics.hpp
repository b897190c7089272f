#pragma once
// How well scores separate two classes (the forecast's evaluation, SI "Machine learning
// model"): the ROC curve and its area, and the precision-recall curve and its area, as
// scikit-learn computes them (roc_curve / roc_auc_score; precision_recall_curve with the area
// by the trapezoidal rule, sklearn.metrics.auc(recall, precision)). Ties in the scores are one
// threshold, so tied scores of both classes count a half in the ROC area.
#include <cstdint>
#include <span>
#include <vector>

namespace cytoquake::analysis {

struct Curve {
  std::vector<double> x, y;  ///< ROC: false- and true-positive rates; PR: recall and precision
  std::vector<double> thresholds;
  double area = 0.0;         ///< NaN when undefined (one class absent)
};

/// `labels` 1 for the positive class; higher scores mean more positive. Throws
/// std::invalid_argument for arrays of different lengths or a NaN score.
Curve roc_curve(std::span<const double> scores, std::span<const std::uint8_t> labels);
Curve precision_recall_curve(std::span<const double> scores, std::span<const std::uint8_t> labels);

}  // namespace cytoquake::analysis

#pragma once
// What the forecast learns from (`cytoquake forecast --inputs`): spectral blocks
// (analysis/forecast/spectrum_features.hpp) and the potential energy U, joined by '+':
// "lambda", "lambda+ipr" (each eigenvalue followed by its IPR), "soft", "stiff", "lambda_min",
// "U", and any union of them ("lambda+ipr+U" is the study's spectrum + IPRs + U). Several
// spectral blocks are concatenated column-wise before standardisation and PCA; U is never
// reduced (the study's 32nd input).
#include <string>
#include <vector>

#include "analysis/forecast/spectrum_features.hpp"

namespace cytoquake::analysis {

struct ForecastInputs {
  std::vector<SpectralInput> spectral;  ///< in the order given, each once; LambdaIpr for lambda+ipr
  bool energy = false;                  ///< U (standardised) as an extra input

  /// The canonical spelling ("lambda+ipr+U"): spectral blocks in the order given, U last.
  std::string name() const;
  /// The study's models: a logistic regression for U and lambda_min (and their union), the
  /// feed-forward network otherwise.
  bool logistic_by_default() const;
};

/// Throws std::invalid_argument naming the offending part and the valid ones: an unknown or
/// repeated name, "ipr" without "lambda", an empty spec.
ForecastInputs parse_forecast_inputs(const std::string& spec);

}  // namespace cytoquake::analysis

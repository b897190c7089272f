#pragma once
// A dense row-major matrix of samples (rows) by features (columns): the inputs of the
// forecast, standardised and reduced by analysis/pca.hpp.
#include <cstddef>
#include <vector>

namespace cytoquake::analysis {

struct FeatureMatrix {
  std::size_t rows = 0, cols = 0;
  std::vector<double> values;  ///< values[r * cols + c]
  double at(std::size_t r, std::size_t c) const { return values[r * cols + c]; }
};

}  // namespace cytoquake::analysis

#pragma once
// Standardisation and principal components of a feature matrix, as the reference study reduces
// the spectra before its forecast (SI, "Machine learning model"): every column standardised
// to zero mean and unit variance (population sd, as scikit-learn's StandardScaler), columns
// without variance dropped, then projected onto the leading principal axes (the right singular
// vectors of the standardised matrix, Eigen's BDCSVD; scikit-learn's PCA). The fit can be made
// on some rows (a training set) and applied to all.
#include <cstddef>
#include <vector>

#include "analysis/feature_matrix.hpp"

namespace cytoquake::analysis {

struct Standardizer {
  std::vector<std::size_t> kept;  ///< columns with variance, in order
  std::vector<double> mean, sd;   ///< of the kept columns
};

/// Fitted on the rows `fit_rows` (all rows when empty); a column whose sd is below 1e-12 of
/// its largest magnitude (or exactly 0) is dropped. Throws std::invalid_argument for an empty
/// fit or a NaN in a fitted row.
Standardizer fit_standardizer(const FeatureMatrix& x, const std::vector<std::size_t>& fit_rows = {});
FeatureMatrix standardize(const FeatureMatrix& x, const Standardizer& s);

struct Pca {
  std::vector<double> axes;               ///< components x features, row-major (unit rows)
  std::size_t components = 0, features = 0;
  std::vector<double> explained_variance;  ///< of each component, as a fraction of the total
  double explained_total = 0.0;            ///< their sum
};

/// The first `components` principal axes of the (already centred) rows `fit_rows` of x (all
/// when empty), at most min(rows, features); signs fixed so that each axis's largest-magnitude
/// entry is positive (scikit-learn's svd_flip convention, up to its choice of the u side).
Pca fit_pca(const FeatureMatrix& x, std::size_t components, const std::vector<std::size_t>& fit_rows = {});
/// x projected onto the axes: rows x components.
FeatureMatrix project(const FeatureMatrix& x, const Pca& p);

}  // namespace cytoquake::analysis

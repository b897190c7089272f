#include "analysis/pca.hpp"

#include <Eigen/Dense>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace cytoquake::analysis {

namespace {

std::vector<std::size_t> rows_or_all(const FeatureMatrix& x, const std::vector<std::size_t>& rows) {
  if (!rows.empty()) {
    for (std::size_t r : rows)
      if (r >= x.rows) throw std::invalid_argument("pca: fit row " + std::to_string(r) + " is out of range");
    return rows;
  }
  std::vector<std::size_t> all(x.rows);
  std::iota(all.begin(), all.end(), std::size_t{0});
  return all;
}

}  // namespace

Standardizer fit_standardizer(const FeatureMatrix& x, const std::vector<std::size_t>& fit_rows) {
  const auto rows = rows_or_all(x, fit_rows);
  if (rows.empty()) throw std::invalid_argument("standardizer: no rows to fit");
  Standardizer s;
  const double n = static_cast<double>(rows.size());
  for (std::size_t c = 0; c < x.cols; ++c) {
    double m = 0.0, big = 0.0;
    for (std::size_t r : rows) {
      const double v = x.at(r, c);
      if (std::isnan(v)) throw std::invalid_argument("standardizer: NaN in row " + std::to_string(r) + ", column " +
                                                     std::to_string(c));
      m += v;
      big = std::max(big, std::abs(v));
    }
    m /= n;
    double var = 0.0;
    for (std::size_t r : rows) var += (x.at(r, c) - m) * (x.at(r, c) - m);
    const double sd = std::sqrt(var / n);
    if (!(sd > 1e-12 * big)) continue;
    s.kept.push_back(c);
    s.mean.push_back(m);
    s.sd.push_back(sd);
  }
  return s;
}

FeatureMatrix standardize(const FeatureMatrix& x, const Standardizer& s) {
  FeatureMatrix out;
  out.rows = x.rows;
  out.cols = s.kept.size();
  out.values.resize(out.rows * out.cols);
  for (std::size_t r = 0; r < x.rows; ++r)
    for (std::size_t k = 0; k < s.kept.size(); ++k)
      out.values[r * out.cols + k] = (x.at(r, s.kept[k]) - s.mean[k]) / s.sd[k];
  return out;
}

Pca fit_pca(const FeatureMatrix& x, std::size_t components, const std::vector<std::size_t>& fit_rows) {
  const auto rows = rows_or_all(x, fit_rows);
  Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(x.cols));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t c = 0; c < x.cols; ++c)
      a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = x.at(rows[i], c);
  Pca p;
  p.features = x.cols;
  if (rows.empty() || x.cols == 0) return p;
  Eigen::BDCSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  const auto& v = svd.matrixV();
  const double total = sv.squaredNorm();
  p.components = std::min<std::size_t>(components, static_cast<std::size_t>(sv.size()));
  p.axes.resize(p.components * p.features);
  for (std::size_t k = 0; k < p.components; ++k) {
    const auto col = v.col(static_cast<Eigen::Index>(k));
    Eigen::Index big = 0;
    col.cwiseAbs().maxCoeff(&big);
    const double sign = col(big) < 0 ? -1.0 : 1.0;
    for (std::size_t c = 0; c < p.features; ++c) p.axes[k * p.features + c] = sign * col(static_cast<Eigen::Index>(c));
    const double e = total > 0 ? sv(static_cast<Eigen::Index>(k)) * sv(static_cast<Eigen::Index>(k)) / total : 0.0;
    p.explained_variance.push_back(e);
    p.explained_total += e;
  }
  return p;
}

FeatureMatrix project(const FeatureMatrix& x, const Pca& p) {
  if (x.cols != p.features)
    throw std::invalid_argument("pca: " + std::to_string(x.cols) + " features, the axes have " +
                                std::to_string(p.features));
  FeatureMatrix out;
  out.rows = x.rows;
  out.cols = p.components;
  out.values.assign(out.rows * out.cols, 0.0);
  for (std::size_t r = 0; r < x.rows; ++r)
    for (std::size_t k = 0; k < p.components; ++k) {
      double s = 0.0;
      for (std::size_t c = 0; c < p.features; ++c) s += x.at(r, c) * p.axes[k * p.features + c];
      out.values[r * out.cols + k] = s;
    }
  return out;
}

}  // namespace cytoquake::analysis

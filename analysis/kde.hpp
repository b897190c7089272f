#pragma once
// A two-dimensional Gaussian kernel density estimate as scipy.stats.gaussian_kde defines it:
// the kernel's covariance is the data's (ddof 1) times Scott's factor squared,
// n^(-1/(d+4)) = n^(-1/6) in two dimensions, and the density is the mean of the kernels.
// For the joint density of (dU, log10 lambda_P) over the quasi-steady state.
#include <cstddef>
#include <span>
#include <vector>

namespace cytoquake::analysis {

struct DensityGrid {
  std::vector<double> x, y;   ///< grid coordinates (nx and ny points, ascending)
  std::vector<double> density;  ///< density[j * nx + i] at (x[i], y[j]); integrates to ~1
  std::size_t points = 0;       ///< data points used
};

/// The KDE of the points (x_k, y_k) on an nx x ny grid spanning the data's range widened by
/// `pad` kernel widths on each side. Empty grids (density NaN-free, no points) for fewer than
/// 3 points or a singular covariance (all points on a line). Throws std::invalid_argument for
/// arrays of different lengths or a grid smaller than 2 x 2.
DensityGrid gaussian_kde_2d(std::span<const double> x, std::span<const double> y, std::size_t nx = 60,
                            std::size_t ny = 60, double pad = 3.0);

}  // namespace cytoquake::analysis

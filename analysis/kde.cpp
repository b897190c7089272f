#include "analysis/kde.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace cytoquake::analysis {

DensityGrid gaussian_kde_2d(std::span<const double> x, std::span<const double> y, std::size_t nx, std::size_t ny,
                            double pad) {
  if (x.size() != y.size())
    throw std::invalid_argument("gaussian_kde_2d: " + std::to_string(x.size()) + " x values but " +
                                std::to_string(y.size()) + " y values");
  if (nx < 2 || ny < 2) throw std::invalid_argument("gaussian_kde_2d: the grid needs at least 2 x 2 points");
  DensityGrid g;
  const std::size_t n = x.size();
  if (n < 3) return g;
  const double dn = static_cast<double>(n);
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < n; ++k) mx += x[k], my += y[k];
  mx /= dn, my /= dn;
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    syy += (y[k] - my) * (y[k] - my);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  const double f2 = std::pow(dn, -1.0 / 3.0);  // Scott's factor squared
  const double cxx = f2 * sxx / (dn - 1.0), cyy = f2 * syy / (dn - 1.0), cxy = f2 * sxy / (dn - 1.0);
  const double det = cxx * cyy - cxy * cxy;
  if (!(det > 1e-14 * cxx * cyy) || !(cxx > 0.0) || !(cyy > 0.0)) return g;
  const double ixx = cyy / det, iyy = cxx / det, ixy = -cxy / det;
  const double norm = 1.0 / (2.0 * std::numbers::pi * std::sqrt(det) * dn);
  const auto [xlo, xhi] = std::minmax_element(x.begin(), x.end());
  const auto [ylo, yhi] = std::minmax_element(y.begin(), y.end());
  const double wx = pad * std::sqrt(cxx), wy = pad * std::sqrt(cyy);
  for (std::size_t i = 0; i < nx; ++i)
    g.x.push_back(*xlo - wx + (*xhi - *xlo + 2.0 * wx) * static_cast<double>(i) / static_cast<double>(nx - 1));
  for (std::size_t j = 0; j < ny; ++j)
    g.y.push_back(*ylo - wy + (*yhi - *ylo + 2.0 * wy) * static_cast<double>(j) / static_cast<double>(ny - 1));
  g.density.assign(nx * ny, 0.0);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      double s = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        const double dx = g.x[i] - x[k], dy = g.y[j] - y[k];
        s += std::exp(-0.5 * (ixx * dx * dx + 2.0 * ixy * dx * dy + iyy * dy * dy));
      }
      g.density[j * nx + i] = norm * s;
    }
  g.points = n;
  return g;
}

}  // namespace cytoquake::analysis

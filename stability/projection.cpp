#include "stability/projection.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace cytoquake::stability {

MotionProjection project_motion(std::span<const double> d_in, const BlockHessian& h,
                                std::span<const double> eigenvalues, std::span<const double> ipr,
                                std::span<const double> vectors, double tau, double lambda_t) {
  const std::size_t n = h.dofs();
  const std::size_t K = eigenvalues.size();
  if (d_in.size() != n) throw std::invalid_argument("project_motion: displacement has the wrong number of dofs");
  if (ipr.size() != K || vectors.size() != n * K)
    throw std::invalid_argument("project_motion: eigenvalues, IPRs and eigenvectors do not match");
  double norm2 = 0.0;
  for (double v : d_in) norm2 += v * v;
  if (!(norm2 > 0.0)) throw std::invalid_argument("project_motion: the displacement is zero");
  const double inv = 1.0 / std::sqrt(norm2);
  std::vector<double> d(n), hd(n);
  for (std::size_t i = 0; i < n; ++i) d[i] = d_in[i] * inv;

  MotionProjection p;
  h.multiply(d, hd);
  for (std::size_t i = 0; i < n; ++i) p.dHd += d[i] * hd[i];
  p.dk.resize(K);
  double soft_sum = 0.0, stiff_sum = 0.0;
  std::size_t soft = 0, stiff = 0;
  for (std::size_t k = 0; k < K; ++k) {
    const double* v = &vectors[k * n];
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += d[i] * v[i];
    p.dk[k] = s;
    p.captured_weight += s * s;
    p.lambda_p += s * s * eigenvalues[k];
    const double nk = ipr[k] > 0.0 ? s * s / ipr[k] : 0.0;
    if (eigenvalues[k] >= lambda_t) {
      stiff_sum += nk;
      ++stiff;
    } else if (eigenvalues[k] >= -tau) {
      soft_sum += nk;
      ++soft;
    }
  }
  const double undefined = std::numeric_limits<double>::quiet_NaN();
  const bool full = p.captured_weight >= 1.0 - kFullCapture;
  p.n_soft = full && soft ? soft_sum / static_cast<double>(soft) : undefined;
  p.n_stiff = full && stiff ? stiff_sum / static_cast<double>(stiff) : undefined;
  p.soft_stiff_ratio = p.n_stiff > 0.0 ? p.n_soft / p.n_stiff : undefined;  // NaN compares false
  if (!full) p.lambda_p = undefined;
  return p;
}

}  // namespace cytoquake::stability

#include "analysis/line_fit.hpp"

#include <limits>

namespace cytoquake::analysis {

Line fit_line(std::span<const double> u, std::span<const double> v) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Line l{kNaN, kNaN, u.size()};
  if (u.size() < 2 || v.size() != u.size()) return l;
  double mu = 0.0, mv = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) mu += u[i], mv += v[i];
  mu /= static_cast<double>(u.size());
  mv /= static_cast<double>(u.size());
  double suu = 0.0, suv = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) suu += (u[i] - mu) * (u[i] - mu), suv += (u[i] - mu) * (v[i] - mv);
  if (!(suu > 0.0)) return l;
  l.slope = suv / suu;
  l.intercept = mv - l.slope * mu;
  return l;
}

}  // namespace cytoquake::analysis

#include "analysis/tension_entropy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace cytoquake::analysis {

std::size_t voxels_along(double side_nm, double voxel_nm) {
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(side_nm / voxel_nm)));
}

double tension_entropy(const sim::Network& net, const sim::ElementTensions& tensions, double voxel_nm) {
  if (!(voxel_nm > 0.0) || !std::isfinite(voxel_nm))
    throw std::invalid_argument("tension entropy: voxel_nm = " + std::to_string(voxel_nm) + " must be in (0, inf)");
  if (tensions.cylinders.size() != net.num_cylinders() || tensions.linkers.size() != net.linkers.size() ||
      tensions.motors.size() != net.motors.size())
    throw std::invalid_argument("tension entropy: the tensions do not match the network's elements");
  std::size_t n[3];
  for (int d = 0; d < 3; ++d) n[d] = voxels_along(net.box[d], voxel_nm);
  // Sparse: a 1 um box has 1,000 voxels, but a larger box with a fine grid need not be dense.
  std::unordered_map<std::size_t, double> load;
  double total = 0.0;
  auto add = [&](const sim::Vec3& r, double t) {
    std::size_t idx[3];
    for (int d = 0; d < 3; ++d) {
      const double v = std::floor(r[d] / voxel_nm);
      idx[d] = v <= 0.0 ? 0 : std::min(n[d] - 1, static_cast<std::size_t>(v));
    }
    load[(idx[0] * n[1] + idx[1]) * n[2] + idx[2]] += std::abs(t);
    total += std::abs(t);
  };
  std::size_t c = 0;
  for (const auto& f : net.filaments)
    for (std::size_t k = 0; k < f.num_cylinders(); ++k) add(0.5 * (f.beads[k] + f.beads[k + 1]), tensions.cylinders[c++]);
  for (std::size_t k = 0; k < net.linkers.size(); ++k)
    add(0.5 * (sim::site_position(net, net.linkers[k].a) + sim::site_position(net, net.linkers[k].b)),
        tensions.linkers[k]);
  for (std::size_t k = 0; k < net.motors.size(); ++k)
    add(0.5 * (sim::site_position(net, net.motors[k].a) + sim::site_position(net, net.motors[k].b)),
        tensions.motors[k]);
  if (!(total > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  // In voxel order, so that the sum does not depend on the hash map's iteration order.
  std::vector<std::pair<std::size_t, double>> cells(load.begin(), load.end());
  std::sort(cells.begin(), cells.end());
  double h = 0.0;
  for (const auto& [voxel, t] : cells) {
    if (t <= 0.0) continue;
    const double p = t / total;
    h -= p * std::log(p);
  }
  return h;
}

}  // namespace cytoquake::analysis

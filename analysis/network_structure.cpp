#include "analysis/network_structure.hpp"

#include <cmath>
#include <limits>

namespace cytoquake::analysis {

double radius_of_gyration(const sim::Network& net) {
  const std::vector<double> x = net.positions();
  const std::size_t n = x.size() / 3;
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  double c[3] = {0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) c[d] += x[3 * i + d];
  for (double& v : c) v /= static_cast<double>(n);
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) s += (x[3 * i + d] - c[d]) * (x[3 * i + d] - c[d]);
  return std::sqrt(s / static_cast<double>(n));
}

std::vector<double> filament_lengths(const sim::Network& net, const sim::MechanicsParams& p) {
  std::vector<double> out;
  out.reserve(net.filaments.size());
  for (const auto& f : net.filaments) {
    double l = 0.0;
    for (std::size_t c = 0; c < f.num_cylinders(); ++c) l += sim::cylinder_rest_length(f, c, p);
    out.push_back(l);
  }
  return out;
}

bool spans_box(const sim::Network& net, const std::vector<std::size_t>& filaments, double margin) {
  for (int d = 0; d < 3; ++d) {
    bool low = false, high = false;
    for (std::size_t k : filaments)
      for (const auto& b : net.filaments.at(k).beads) {
        low = low || b[d] < margin * net.box[d];
        high = high || b[d] > (1.0 - margin) * net.box[d];
      }
    if (!(low && high)) return false;
  }
  return !filaments.empty();
}

NetworkStructure network_structure(const sim::Network& net, const sim::MechanicsParams& p) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  NetworkStructure s;
  s.radius_of_gyration_nm = radius_of_gyration(net);
  s.filament_lengths_nm = filament_lengths(net, p);
  s.filaments = net.filaments.size();
  s.linkers = net.linkers.size();
  s.motors = net.motors.size();
  if (s.filaments == 0) {
    s.filament_length_mean_nm = s.filament_length_sd_nm = kNaN;
  } else {
    double m = 0.0, v = 0.0;
    for (double l : s.filament_lengths_nm) m += l;
    m /= static_cast<double>(s.filaments);
    for (double l : s.filament_lengths_nm) v += (l - m) * (l - m);
    s.filament_length_mean_nm = m;
    s.filament_length_sd_nm = std::sqrt(v / static_cast<double>(s.filaments));
  }
  const Components clusters = connected_components(filament_graph(net, {.edge_threshold = 1, .count_motors = true}));
  s.largest_cluster = clusters.largest;
  std::vector<std::size_t> members;
  for (std::size_t k = 0; k < s.filaments; ++k)
    if (clusters.membership[k] == clusters.largest_index) members.push_back(k);
  s.largest_cluster_spans = s.filaments > 0 && spans_box(net, members);
  s.linker_graph_components = connected_components(filament_graph(net)).count;
  return s;
}

}  // namespace cytoquake::analysis

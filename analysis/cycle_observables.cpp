#include "analysis/cycle_observables.hpp"

#include <limits>

#include "analysis/filament_displacement.hpp"
#include "analysis/filament_graph.hpp"
#include "analysis/tension_entropy.hpp"
#include "sim/core/tensions.hpp"

namespace cytoquake::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

CycleObservablesTracker::CycleObservablesTracker(const sim::MechanicsParams& mechanics, const ObservablesParams& params)
    : mechanics_(mechanics), params_(params) {
  params_.validate();
}

double CycleObservablesTracker::entropy(const sim::Network& net) const {
  return tension_entropy(net, sim::element_tensions(net, mechanics_), params_.voxel_nm);
}

void CycleObservablesTracker::prime(const sim::Network& net, double t) { previous_ = Previous{net, t, entropy(net)}; }

CycleObservables CycleObservablesTracker::next(const sim::Network& net, double t) {
  CycleObservables o;
  o.tension_entropy = entropy(net);
  const FilamentGraph g =
      filament_graph(net, {.edge_threshold = static_cast<std::size_t>(params_.edge_threshold), .count_motors = false});
  const Components components = connected_components(g);
  o.mean_node_connectivity = mean_node_connectivity(g, components);
  o.graph_components = static_cast<std::int64_t>(components.count);
  if (previous_) {
    const NetworkDisplacement d = network_displacement(previous_->network, net);
    o.displacement_nm = d.total_nm;
    o.filament_displacement_nm = d.per_filament_nm;
    const double dt = t - previous_->t;
    o.mean_filament_speed_nm_s = d.matched > 0 && dt > 0.0 ? d.total_nm / static_cast<double>(d.matched) / dt : kNaN;
    o.dH = o.tension_entropy - previous_->tension_entropy;
  } else {
    o.displacement_nm = o.mean_filament_speed_nm_s = o.dH = kNaN;
    o.filament_displacement_nm.assign(net.filaments.size(), kNaN);
  }
  previous_ = Previous{net, t, o.tension_entropy};
  return o;
}

}  // namespace cytoquake::analysis

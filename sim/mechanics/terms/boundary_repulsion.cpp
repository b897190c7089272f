#include "sim/mechanics/terms/boundary_repulsion.hpp"

namespace cytoquake::sim {

BoundaryRepulsion::BoundaryRepulsion(const Network& net, const MechanicsParams& p)
    : eps_(p.boundary_eps), inv_lambda_(1.0 / p.boundary_screening_length), box_(net.box), nbeads_(net.num_beads()) {
  filament_.reserve(nbeads_);
  local_.reserve(nbeads_);
  for (std::size_t fi = 0; fi < net.filaments.size(); ++fi)
    for (std::size_t b = 0; b < net.filaments[fi].beads.size(); ++b) {
      filament_.push_back(static_cast<std::uint32_t>(fi));
      local_.push_back(static_cast<std::uint32_t>(b));
    }
}

std::string BoundaryRepulsion::describe_element(std::size_t e) const {
  return "filament " + std::to_string(filament_[e]) + ", bead " + std::to_string(local_[e]);
}

}  // namespace cytoquake::sim

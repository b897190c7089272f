#include "sim/mechanics/terms/filament_bending.hpp"

namespace cytoquake::sim {

FilamentBending::FilamentBending(const Network& net, const MechanicsParams& p) : eps_(p.filament_bending_eps) {
  const auto off = net.bead_offsets();
  for (std::size_t fi = 0; fi < net.filaments.size(); ++fi) {
    const auto nc = net.filaments[fi].num_cylinders();
    for (std::size_t c = 0; c + 1 < nc; ++c)
      hinge_.push_back(
          {static_cast<std::uint32_t>(off[fi] + c), static_cast<std::uint32_t>(fi), static_cast<std::uint32_t>(c)});
  }
}

std::string FilamentBending::describe_element(std::size_t e) const {
  return "filament " + std::to_string(hinge_[e].filament) + ", cylinders " + std::to_string(hinge_[e].cylinder) + "-" +
         std::to_string(hinge_[e].cylinder + 1);
}

}  // namespace cytoquake::sim

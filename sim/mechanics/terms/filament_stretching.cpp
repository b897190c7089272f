#include "sim/mechanics/terms/filament_stretching.hpp"

namespace cytoquake::sim {

FilamentStretching::FilamentStretching(const Network& net, const MechanicsParams& p) : k_(p.filament_stretching_k) {
  const auto off = net.bead_offsets();
  cyl_.reserve(net.num_cylinders());
  for (std::size_t fi = 0; fi < net.filaments.size(); ++fi) {
    const auto& fil = net.filaments[fi];
    for (std::size_t c = 0; c < fil.num_cylinders(); ++c)
      cyl_.push_back({static_cast<std::uint32_t>(off[fi] + c), static_cast<std::uint32_t>(fi),
                      static_cast<std::uint32_t>(c), cylinder_rest_length(fil, c, p)});
  }
}

std::string FilamentStretching::describe_element(std::size_t e) const {
  return "filament " + std::to_string(cyl_[e].filament) + ", cylinder " + std::to_string(cyl_[e].cylinder);
}

}  // namespace cytoquake::sim

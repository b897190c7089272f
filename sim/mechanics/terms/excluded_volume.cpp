#include "sim/mechanics/terms/excluded_volume.hpp"

#include <string>

namespace cytoquake::sim {

ExcludedVolume::ExcludedVolume(const Network& net, const MechanicsParams& p)
    : k_(p.excluded_volume_k), pairs_(net, p.excluded_volume_cutoff) {}

std::string ExcludedVolume::describe_element(std::size_t e) const {
  const auto [i, j] = pairs_.active()[e];
  const auto& a = pairs_.cylinder(i);
  const auto& b = pairs_.cylinder(j);
  return "filament " + std::to_string(a.filament) + " cylinder " + std::to_string(a.cylinder) + " with filament " +
         std::to_string(b.filament) + " cylinder " + std::to_string(b.cylinder);
}

void ExcludedVolume::update(std::span<const double> x) {
  if (k_ != 0.0) pairs_.update(x);
}

}  // namespace cytoquake::sim

#include "sim/mechanics/terms/linker_stretching.hpp"

namespace cytoquake::sim {

LinkerStretching::LinkerStretching(const Network& net, const MechanicsParams& p) : SiteSpringTerm("linker") {
  const auto off = net.bead_offsets();
  for (std::size_t i = 0; i < net.linkers.size(); ++i) {
    const Linker& l = net.linkers[i];
    add(off, i, l.a, l.b, l.rest_length, p.linker_stretching_k);
  }
}

}  // namespace cytoquake::sim

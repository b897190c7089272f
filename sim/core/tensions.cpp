#include "sim/core/tensions.hpp"

namespace cytoquake::sim {

double cylinder_tension(const Filament& f, std::size_t c, const MechanicsParams& p) {
  return spring_tension(p.filament_stretching_k, norm(f.beads[c + 1] - f.beads[c]), cylinder_rest_length(f, c, p));
}

double linker_tension(const Network& net, const Linker& l, const MechanicsParams& p) {
  return spring_tension(p.linker_stretching_k, norm(site_position(net, l.a) - site_position(net, l.b)), l.rest_length);
}

double motor_tension(const Network& net, const Motor& m, const MechanicsParams& p) {
  return spring_tension(p.motor_head_stretching_k * m.heads_bound,
                        norm(site_position(net, m.a) - site_position(net, m.b)), m.rest_length);
}

ElementTensions element_tensions(const Network& net, const MechanicsParams& p) {
  ElementTensions t;
  for (const auto& f : net.filaments)
    for (std::size_t c = 0; c < f.num_cylinders(); ++c) t.cylinders.push_back(cylinder_tension(f, c, p));
  for (const auto& l : net.linkers) t.linkers.push_back(linker_tension(net, l, p));
  for (const auto& m : net.motors) t.motors.push_back(motor_tension(net, m, p));
  return t;
}

}  // namespace cytoquake::sim

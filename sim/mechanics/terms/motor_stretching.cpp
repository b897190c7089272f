#include "sim/mechanics/terms/motor_stretching.hpp"

namespace cytoquake::sim {

MotorStretching::MotorStretching(const Network& net, const MechanicsParams& p) : SiteSpringTerm("motor") {
  const auto off = net.bead_offsets();
  for (std::size_t i = 0; i < net.motors.size(); ++i) {
    const Motor& m = net.motors[i];
    add(off, i, m.a, m.b, m.rest_length, p.motor_head_stretching_k * m.heads_bound);
  }
}

}  // namespace cytoquake::sim

#pragma once
// NMIIA minifilament stretching, one element per bound motor:
//   U = 1/2 K_head N_bound (l - l0)^2,
// the bound heads sharing the load in parallel (K = motor_head_stretching_k * heads_bound).
#include "sim/mechanics/terms/site_spring.hpp"

namespace cytoquake::sim {

class MotorStretching final : public SiteSpringTerm {
 public:
  MotorStretching(const Network& net, const MechanicsParams& p);
  std::string_view name() const override { return "motor"; }
};

}  // namespace cytoquake::sim

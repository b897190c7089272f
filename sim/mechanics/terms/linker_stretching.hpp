#pragma once
// alpha-actinin stretching, one element per bound linker:  U = 1/2 K (l - l0)^2,
// K = linker_stretching_k (pN/nm), l0 the linker's rest length (its length at binding).
#include "sim/mechanics/terms/site_spring.hpp"

namespace cytoquake::sim {

class LinkerStretching final : public SiteSpringTerm {
 public:
  LinkerStretching(const Network& net, const MechanicsParams& p);
  std::string_view name() const override { return "linker"; }
};

}  // namespace cytoquake::sim

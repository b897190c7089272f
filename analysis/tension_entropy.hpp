#pragma once
// The Shannon entropy of the spatial distribution of tension (reference study, "Entropy of
// spatial tension distribution"): the box cut into cubic voxels of edge `voxel_nm` (the
// study's 100 nm), |T_n| of every cylinder, linker and motor summed into the voxel of its
// centre of mass, normalised to P_ijk, and H = -sum P_ijk ln P_ijk (nats; empty voxels add 0).
// A box side that is not a whole number of voxels ends in a thinner last layer; a centre on
// or beyond a face (the walls are soft) goes to the boundary voxel.
#include <cstddef>

#include "sim/core/network.hpp"
#include "sim/core/tensions.hpp"

namespace cytoquake::analysis {

/// Voxels along each axis: ceil(L / voxel_nm).
std::size_t voxels_along(double side_nm, double voxel_nm);

/// H in nats for the given tensions (sim::element_tensions of `net`, pN); NaN when the total
/// |T| is 0. Throws std::invalid_argument for voxel_nm <= 0 or tension arrays that do not
/// match the network.
double tension_entropy(const sim::Network& net, const sim::ElementTensions& tensions, double voxel_nm);

}  // namespace cytoquake::analysis

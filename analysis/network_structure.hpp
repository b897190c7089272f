#pragma once
// Structural measures of one configuration (the reference study's SI figures of filament
// lengths and network size): radius of gyration, filament lengths, bound elements, the largest
// cross-linked cluster and whether it spans the box (percolates). Lengths nm.
#include <cstddef>
#include <vector>

#include "analysis/filament_graph.hpp"
#include "sim/core/mechanics_params.hpp"
#include "sim/core/network.hpp"

namespace cytoquake::analysis {

/// sqrt(<|x - <x>|^2>) over every bead, nm; NaN for a network without beads.
double radius_of_gyration(const sim::Network& net);

/// Contour (rest) length of every filament, nm: its monomers times the monomer length, in
/// filament order.
std::vector<double> filament_lengths(const sim::Network& net, const sim::MechanicsParams& p);

/// Whether the beads of the given filaments come within `margin` (a fraction of the box side)
/// of both opposite walls, on every axis: the cluster spans the box (percolates).
bool spans_box(const sim::Network& net, const std::vector<std::size_t>& filaments, double margin = 0.1);

struct NetworkStructure {
  double radius_of_gyration_nm = 0.0;
  double filament_length_mean_nm = 0.0;  ///< NaN without filaments
  double filament_length_sd_nm = 0.0;    ///< population sd (ddof 0); NaN without filaments
  std::vector<double> filament_lengths_nm;
  std::size_t filaments = 0, linkers = 0, motors = 0;
  /// The largest cluster of filaments joined by linkers or motors (one element suffices).
  std::size_t largest_cluster = 0;
  bool largest_cluster_spans = false;    ///< spans_box with the 10% margin
  std::size_t linker_graph_components = 0;  ///< components of the linker-only graph (threshold 1)
};

NetworkStructure network_structure(const sim::Network& net, const sim::MechanicsParams& p);

}  // namespace cytoquake::analysis

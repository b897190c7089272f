#pragma once
// Filament displacements between two configurations of a network (SI, "Filament
// displacements"): the area between a filament's old and new bead chains, triangulated, divided
// by the mean of the two contour lengths, d = 2 A_tot / (L_x + L_y) (nm).
//
// Beads are aligned by their stable ids, not by index: filaments grow and shrink at both ends
// here, so index alignment would shift a filament by a cylinder whenever its minus end
// changed. Aligned beads form one contiguous run in both chains (beads are only added or
// removed at the ends); between consecutive aligned beads i, i+1 the quadrilateral
// (x_i, x_(i+1), y_(i+1), y_i) is the SI's pair of triangles (x_i, x_(i+1), y_i) and
// (x_(i+1), y_(i+1), y_i). A bead present in one configuration only (beyond either end of the
// aligned run) spans a triangle with its neighbour towards the run and the other chain's
// nearest aligned end bead: on a filament whose minus end did not change this is exactly the
// SI's extra triangles on the last bead. Filaments are matched by their shared bead ids; a
// filament sharing no bead with the other configuration has no displacement.
#include <cstddef>
#include <limits>
#include <vector>

#include "sim/core/network.hpp"

namespace cytoquake::analysis {

/// Area of the triangle (a, b, c), nm^2.
double triangle_area(const sim::Vec3& a, const sim::Vec3& b, const sim::Vec3& c);

/// Contour length of a bead chain, nm (sum of its segment lengths).
double contour_length(const std::vector<sim::Vec3>& beads);

/// d = 2 A_tot / (L_x + L_y) between two configurations x (before) and y (after) of one
/// filament, beads aligned by id as above. NaN when they share no bead id or both contour
/// lengths are 0. Throws std::invalid_argument when a chain's ids and beads differ in number
/// or the shared ids are not one contiguous run in the same order in both.
double filament_displacement(const sim::Filament& x, const sim::Filament& y);

struct NetworkDisplacement {
  /// d of every filament of the later configuration, in its filament order (NaN for one
  /// without a predecessor).
  std::vector<double> per_filament_nm;
  double total_nm = 0.0;        ///< sum over matched filaments (the study's total displacement)
  std::size_t matched = 0;      ///< filaments of the later configuration with a predecessor
};

/// Displacements from configuration `before` to `after` (filaments matched by bead id).
NetworkDisplacement network_displacement(const sim::Network& before, const sim::Network& after);

}  // namespace cytoquake::analysis

#pragma once
// The mechanical state of a network: filaments as chains of beads, and the linkers and
// motors bound between them. Units nm. Beads of a filament run from its minus end to its
// plus end; cylinder c joins beads c and c+1.
#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/core/mechanics_params.hpp"
#include "sim/core/vec3.hpp"

namespace cytoquake::sim {

/// A point on a cylinder: `position` in [0, 1] runs from bead `cylinder` (0) to bead
/// `cylinder + 1` (1) of filament `filament`; its force is shared by those two beads.
struct BindingSite {
  std::size_t filament = 0;
  std::size_t cylinder = 0;
  double position = 0.0;
  friend bool operator==(const BindingSite&, const BindingSite&) = default;
};

struct Filament {
  std::vector<Vec3> beads;                      ///< nm, minus end first
  std::vector<std::int64_t> cylinder_monomers;  ///< one per cylinder; rest length = monomers * monomer_length
  /// One stable id per bead, unique in the network and never reused (beads added later get
  /// new ids), so that displacements can be matched across configurations.
  std::vector<std::uint64_t> bead_ids;
  std::size_t num_cylinders() const { return beads.empty() ? 0 : beads.size() - 1; }
  friend bool operator==(const Filament&, const Filament&) = default;
};

/// alpha-actinin cross-linker: 1/2 K (l - l0)^2.
struct Linker {
  BindingSite a, b;
  double rest_length = 0.0;  ///< nm
  friend bool operator==(const Linker&, const Linker&) = default;
};

/// NMIIA minifilament: 1/2 K_head N_bound (l - l0)^2.
struct Motor {
  BindingSite a, b;
  double rest_length = 0.0;      ///< nm
  std::int64_t heads_total = 0;  ///< N_total
  double heads_bound = 0.0;      ///< N_bound, real-valued (parallel cluster model)
  friend bool operator==(const Motor&, const Motor&) = default;
};

/// Raised for a structurally invalid network; the message names the element.
class NetworkError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The walls are soft (eps_b exp(-d/lambda)), so a minimised bead may sit slightly outside
/// the box. Positions up to this many screening lengths outside are accepted (27 nm at the
/// defaults; holding a bead there takes eps_b/lambda e^10 ~ 3e5 pN); beyond is an error.
inline constexpr double kWallPenetrationLengths = 10.0;

/// Largest box side accepted, nm (1 mm): far beyond any cell, and it keeps the grids that
/// scale with the box (the excluded-volume cell list, compartments) within memory.
inline constexpr double kMaxBoxSide = 1e6;
/// Cylinders shorter than this (nm) are coincident beads: their direction is undefined and
/// every bending and excluded-volume term divides by the length.
inline constexpr double kMinCylinderLength = 1e-6;
/// Two cylinders (neither the same nor adjacent in a filament) whose segments come closer than
/// this (nm) cross each other: the excluded-volume integral diverges there.
inline constexpr double kMinCylinderSeparation = 1e-6;

struct Network {
  std::array<double, 3> box{0.0, 0.0, 0.0};  ///< nm; the box spans [0, L] on each axis
  std::vector<Filament> filaments;
  std::vector<Linker> linkers;
  std::vector<Motor> motors;
  std::uint64_t next_bead_id = 0;  ///< the id the next new bead gets (> every id in use)

  /// Gives every bead of every filament a fresh id (0, 1, ... in order) and sets
  /// next_bead_id; for networks built without ids.
  void assign_bead_ids();

  std::size_t num_beads() const;
  std::size_t num_cylinders() const;
  /// Index of filament f's first bead in the flat coordinate array (beads of filament 0 first).
  std::vector<std::size_t> bead_offsets() const;

  /// Every bead's id, in the order of positions().
  std::vector<std::uint64_t> bead_id_list() const;

  /// Flat coordinates x0 y0 z0 x1 ... in filament order.
  std::vector<double> positions() const;
  void set_positions(std::span<const double> x);

  /// Structural and geometric checks against the model parameters: bead counts, indices,
  /// positions in [0, 1], beads inside the box (up to kWallPenetrationLengths screening
  /// lengths beyond a wall), finite values, monomer counts in
  /// [1, cylinder_monomers], heads_bound in [0, heads_total], one unique bead id per bead
  /// below next_bead_id. Throws NetworkError naming the element.
  void validate(const MechanicsParams& params) const;

  friend bool operator==(const Network&, const Network&) = default;
};

/// Rest length of cylinder c of filament f, nm: its monomers times the monomer length.
inline double cylinder_rest_length(const Filament& f, std::size_t c, const MechanicsParams& p) {
  return static_cast<double>(f.cylinder_monomers[c]) * p.monomer_length;
}

/// Position of a binding site, interpolated between the cylinder's beads.
Vec3 site_position(const Network& net, const BindingSite& s);

}  // namespace cytoquake::sim

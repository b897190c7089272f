#pragma once
// The reaction-diffusion grid: cubic compartments of side L_comp filling the box, each
// holding copy numbers of the diffusing species. A copy jumps to each face-neighbouring
// compartment with rate D / L_comp^2; walls are reflecting (no jumps out of the box).
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <stdexcept>
#include <vector>

#include "sim/chemistry/next_reaction.hpp"
#include "sim/core/vec3.hpp"

namespace cytoquake::sim {

class CompartmentGrid {
 public:
  /// box in nm; every side must be a whole number of compartments (to 1e-9 relative).
  CompartmentGrid(const std::array<double, 3>& box, double side);

  std::size_t size() const { return n_[0] * n_[1] * n_[2]; }
  const std::array<std::size_t, 3>& dims() const { return n_; }
  double side() const { return side_; }
  /// Compartment of a point (points outside the box map to the nearest compartment).
  std::size_t index_of(const Vec3& p) const;
  std::array<std::size_t, 3> coords(std::size_t c) const;
  /// Every compartment that the box [lo, hi] meets (out is overwritten), in index order.
  void compartments_in_box(const Vec3& lo, const Vec3& hi, std::vector<std::uint32_t>& out) const;
  /// Face neighbours of c (at most 6), in the order -x, +x, -y, +y, -z, +z where present.
  std::span<const std::uint32_t> neighbors(std::size_t c) const {
    return {nbr_.data() + nbr_start_[c], nbr_start_[c + 1] - nbr_start_[c]};  // nbr_ is empty for one compartment
  }

 private:
  std::array<std::size_t, 3> n_{};
  double side_;
  std::vector<std::uint32_t> nbr_;
  std::vector<std::size_t> nbr_start_;
};

/// Diffusion of one or more species on a grid as a ReactionSystem: one reaction per species s
/// and compartment c, a jump of one copy out of c, with propensity (D_s / L_comp^2) n_s(c)
/// deg(c), deg(c) the number of face neighbours of c; the neighbour it jumps to is drawn
/// uniformly when it fires. This is the sum of the deg(c) jump channels of equal propensity
/// (one per neighbour), so the process is the same; one reaction instead of deg(c) keeps a
/// jump's propensity updates at two (its source and its target). Other reaction systems
/// (the full mechanochemistry) embed the same reactions.
class DiffusionSystem : public ReactionSystem {
 public:
  /// rates[s] = D_s / L_comp^2 in 1/s; copies[s][c] the initial copy numbers; rng draws the
  /// target of every jump (the engine of the NRM that drives the system). grid and rng must
  /// outlive this object.
  DiffusionSystem(const CompartmentGrid& grid, std::vector<double> rates,
                  std::vector<std::vector<std::int64_t>> copies, std::mt19937_64& rng);

  std::size_t num_reactions() const override { return rate_.size() * grid_.size(); }
  double propensity(std::size_t r) const override {
    const std::size_t s = r / grid_.size(), c = r % grid_.size();
    return rate_[s] * static_cast<double>(copies_[s][c]) * degree_[c];
  }
  /// Moves one copy from the reaction's compartment to a uniformly drawn neighbour.
  void fire(std::size_t r) override;
  /// The jump reactions of the last fire()'s species out of its source and its target.
  std::span<const std::uint32_t> dependents(std::size_t r) const override;

  /// The jump reaction of a species out of compartment c.
  std::size_t reaction(std::size_t species, std::size_t c) const { return species * grid_.size() + c; }
  /// What the last fire() moved.
  struct Hop {
    std::size_t species = 0, from = 0, to = 0;
  };
  const Hop& last_hop() const { return hop_; }

  std::int64_t copies(std::size_t species, std::size_t c) const { return copies_[species][c]; }
  std::int64_t total(std::size_t species) const;
  const std::vector<std::vector<std::int64_t>>& all_copies() const { return copies_; }
  /// Changes a copy number from outside the diffusion reactions (a reaction of an embedding
  /// system); throws std::logic_error if it would become negative.
  void add_copies(std::size_t species, std::size_t c, std::int64_t delta);

 private:
  const CompartmentGrid& grid_;
  std::vector<double> rate_;
  std::vector<std::vector<std::int64_t>> copies_;
  std::vector<double> degree_;  ///< per compartment: its number of face neighbours
  std::mt19937_64& rng_;
  Hop hop_;
  mutable std::array<std::uint32_t, 2> deps_{};
};

}  // namespace cytoquake::sim

#pragma once
// The reaction-diffusion grid: cubic compartments of side L_comp filling the box, each
// holding copy numbers of the diffusing species. A copy jumps to each face-neighbouring
// compartment with rate D / L_comp^2 (so the propensity of one jump channel is
// D / L_comp^2 * n); walls are reflecting (no jumps out of the box).
#include <array>
#include <cstddef>
#include <cstdint>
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

/// Diffusion of one or more species on a grid as a ReactionSystem: reaction
/// (species s, compartment c, k-th neighbour) moves one copy from c to that neighbour.
/// Other reaction systems (the full mechanochemistry) embed the same channels.
class DiffusionSystem : public ReactionSystem {
 public:
  /// rates[s] = D_s / L_comp^2 in 1/s; copies[s][c] the initial copy numbers.
  DiffusionSystem(const CompartmentGrid& grid, std::vector<double> rates,
                  std::vector<std::vector<std::int64_t>> copies);

  std::size_t num_reactions() const override { return channels_.size(); }
  double propensity(std::size_t r) const override {
    const Channel& ch = channels_[r];
    return rate_[ch.species] * static_cast<double>(copies_[ch.species][ch.from]);
  }
  void fire(std::size_t r) override;
  std::span<const std::uint32_t> dependents(std::size_t r) const override;

  std::int64_t copies(std::size_t species, std::size_t c) const { return copies_[species][c]; }
  std::int64_t total(std::size_t species) const;
  const std::vector<std::vector<std::int64_t>>& all_copies() const { return copies_; }
  /// Changes a copy number from outside the diffusion channels (a reaction of an embedding
  /// system); throws std::logic_error if it would become negative.
  void add_copies(std::size_t species, std::size_t c, std::int64_t delta);
  /// The jump channels leaving compartment c for a species: [first, last).
  std::pair<std::size_t, std::size_t> channels_from(std::size_t species, std::size_t c) const {
    const std::size_t k = species * grid_.size() + c;
    return {first_channel_[k], first_channel_[k + 1]};
  }
  std::size_t channel_species(std::size_t r) const { return channels_[r].species; }
  /// Source and target compartment of channel r.
  std::pair<std::size_t, std::size_t> channel_compartments(std::size_t r) const {
    return {channels_[r].from, channels_[r].to};
  }

 private:
  struct Channel {
    std::uint32_t species, from, to;
  };
  const CompartmentGrid& grid_;
  std::vector<double> rate_;
  std::vector<std::vector<std::int64_t>> copies_;
  std::vector<Channel> channels_;
  std::vector<std::size_t> first_channel_;  // per (species, compartment): its channels are contiguous
  mutable std::vector<std::uint32_t> dep_buf_;
};

}  // namespace cytoquake::sim

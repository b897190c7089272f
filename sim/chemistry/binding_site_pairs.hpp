#pragma once
// The free binding-site pairs of one species (alpha-actinin or NMIIA) within its binding
// window, from which a binding reaction of a compartment draws (docs/model.md, "Binding").
//
// Sites sit at fixed distances along each cylinder (sites_per_cylinder of them, at the
// centres of equal intervals of the full cylinder length). A site pair is a candidate of
// compartment c if its two sites lie on different filaments, their distance is within
// [min_distance, max_distance] and the midpoint of the two sites lies in c. The pairs are
// neither listed nor counted: a cylinder's sites form a group, and the group pairs whose
// distance bounds overlap the window are kept, each under every compartment its pair
// midpoints may lie in. A compartment's binding propensity uses all site pairs of its group
// pairs (an upper bound, rate_weight), and a draw picks one of them uniformly and binds it
// only if both sites are free, it is in the window and its midpoint is in the compartment:
// the thinning of a Poisson process, exact (Lewis and Shedler 1979; the rejection-based SSA
// of Thanh et al. 2014), with the rate per valid pair unchanged. NMIIA (by_sites): the
// candidates of compartment c are the ordered pairs of the sites within max_distance / 2 of
// it (every valid pair whose midpoint is in c has both sites there), so no pairs are built
// at all: its 175-225 nm window holds a few percent of a contracted network's site pairs,
// and bindings are rare, so rejected draws cost far less than a group-pair build.
//
// The set is built from the network at its current positions and then kept through a
// chemistry step: sites taken by a binding or a walking motor end, and sites whose cylinder
// or monomer is lost, are marked invalid; sites stay where they were built (the positions of
// one minimised configuration: the rates are constant through a step).
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "sim/chemistry/compartments.hpp"
#include "sim/core/mechanics_params.hpp"
#include "sim/core/network.hpp"

namespace cytoquake::sim {

/// What a pair set reads of the current state (owned by the chemistry).
struct SiteContext {
  const Network& net;
  const MechanicsParams& mech;
  const CompartmentGrid& grid;
  /// Per filament: minus-end cylinders added since the last build of any pair set (negative
  /// for removed ones), so that a site built on cylinder c is on cylinder c + shift now.
  std::span<const std::int32_t> cylinder_shift;
};

class BindingSitePairs {
 public:
  struct Window {
    std::int64_t sites_per_cylinder;
    double spacing;       ///< nm between sites along a cylinder
    double min_distance;  ///< nm
    double max_distance;  ///< nm
    bool by_sites;        ///< draw from per-compartment site lists (above)
  };
  static constexpr std::uint32_t kNoCompartment = 0xffffffffu;

  /// Builds the set at the network's positions; `held` are the sites of the bound elements
  /// of this species (not free). The arrays keep their capacity from the last build.
  void build(const SiteContext& ctx, const Window& w, std::span<const BindingSite> held);
  /// Not built: no candidates anywhere (and the memory released).
  void clear() { *this = BindingSitePairs{}; }
  bool built() const { return built_; }

  /// The number of candidate pairs of compartment c (the propensity's bound): the site pairs
  /// of its group pairs, or with by_sites half the ordered pairs of its sites (each
  /// unordered pair is drawn in either order). 0 when not built.
  double rate_weight(std::size_t c) const;

  /// One binding draw in compartment c (rate_weight(c) > 0): a candidate pair, uniform; if
  /// it is a free pair of c, its two sites are taken and returned as they are now.
  std::optional<std::array<BindingSite, 2>> draw(const SiteContext& ctx, std::mt19937_64& rng, std::size_t c);

  /// After a (de)polymerisation of filament f: sites whose cylinder or monomer is gone.
  void invalidate_filament(const SiteContext& ctx, std::uint32_t f);
  /// An element end now holds b: the free site under it is taken.
  void invalidate_near(const SiteContext& ctx, const BindingSite& b);

  /// Free site pairs in the window by the compartment of their midpoint, counted by a pass
  /// over the candidates (a diagnostic; all 0 when not built).
  std::vector<std::size_t> free_pairs_by_compartment(const SiteContext& ctx) const;

 private:
  struct Site {
    std::uint32_t filament;
    /// Cylinder index minus the filament's cylinder shift at the build, so that cylinder +
    /// shift is always the current index (may be negative).
    std::int32_t cylinder;
    double distance;   ///< nm from the anchor bead, along the cylinder's rest length
    bool anchor_plus;  ///< measured from bead cylinder + 1 (the minus-end cylinder)
  };
  struct GroupPair {
    std::uint32_t g, h;  ///< groups, g < h (so every site of g is below every site of h)
    std::uint32_t comp;  ///< the compartment of all its pair midpoints, or kNoCompartment
    bool all_in;         ///< every site pair of the two groups is in the window
  };
  /// Relative margin (of the window's upper end) by which a group pair's distance bounds
  /// must clear the window for its site pairs to be decided without per-site tests.
  static constexpr double kPairMargin = 1e-9;

  BindingSite site_now(const SiteContext& ctx, const Site& s) const;
  // The compartment of site pair (i, j) of group pair gp if it is in the window, else
  // kNoCompartment.
  std::uint32_t pair_compartment(const SiteContext& ctx, const GroupPair& gp, std::uint32_t i, std::uint32_t j) const;
  // The same for two sites of a by_sites set (kNoCompartment also for one filament).
  std::uint32_t site_pair_compartment(const SiteContext& ctx, std::uint32_t i, std::uint32_t j) const;
  bool in_window(std::uint32_t i, std::uint32_t j) const;
  // The compartment of the midpoint of sites i and j (in index order, so the same number
  // wherever it is computed).
  std::uint32_t midpoint_compartment(const SiteContext& ctx, std::uint32_t i, std::uint32_t j) const;
  // Site pairs of the group pairs of compartment c.
  std::uint64_t weight(std::size_t c) const {
    const std::uint32_t a = comp_gp_start_[c], b = comp_gp_start_[c + 1];
    return a == b ? 0 : comp_weight_end_[b - 1] - (a == 0 ? 0 : comp_weight_end_[a - 1]);
  }

  bool built_ = false;
  bool by_sites_ = false;
  double spacing_ = 0.0;                  ///< nm
  double dmin2_ = 0.0, dmax2_ = 0.0;      ///< the window, nm^2
  std::vector<Site> sites_;
  std::vector<bool> site_valid_;
  std::vector<Vec3> points_;                   ///< site positions at the build, nm
  std::vector<std::uint32_t> filament_site_start_;  ///< CSR: sites of each filament
  std::vector<std::uint32_t> comp_site_start_, comp_site_list_;  ///< CSR over compartments (by_sites)
  std::vector<std::uint32_t> group_first_;  ///< CSR over sites: group k = [first[k], first[k+1])
  std::vector<GroupPair> group_pairs_;
  /// CSR over compartments: the group pairs whose midpoints may lie in each one, and the
  /// running sum of their sizes |g| |h| (over the whole list).
  std::vector<std::uint32_t> comp_gp_start_, comp_gp_list_;
  std::vector<std::uint64_t> comp_weight_end_;
};

}  // namespace cytoquake::sim

#include "sim/chemistry/binding_site_pairs.hpp"

#include <algorithm>
#include <cmath>

#include "sim/chemistry/uniform_index.hpp"
#include "sim/core/cell_list.hpp"

namespace cytoquake::sim {

BindingSite BindingSitePairs::site_now(const SiteContext& ctx, const Site& s) const {
  const std::size_t c = static_cast<std::size_t>(static_cast<std::int64_t>(s.cylinder) + ctx.cylinder_shift[s.filament]);
  const double l0 = cylinder_rest_length(ctx.net.filaments[s.filament], c, ctx.mech);
  return {s.filament, c, s.anchor_plus ? 1.0 - s.distance / l0 : s.distance / l0};
}

void BindingSitePairs::build(const SiteContext& ctx, const Window& w, std::span<const BindingSite> held_sites) {
  const double spacing = w.spacing;
  const double dmin = w.min_distance, dmax = w.max_distance;
  const Network& net = ctx.net;
  const CompartmentGrid& grid = ctx.grid;
  sites_.clear();
  site_valid_.clear();
  points_.clear();
  group_first_.clear();
  group_pairs_.clear();
  comp_gp_start_.assign(grid.size() + 1, 0);
  comp_gp_list_.clear();
  comp_weight_end_.clear();
  filament_site_start_.clear();
  by_sites_ = w.by_sites;
  spacing_ = spacing;
  comp_site_start_.assign(grid.size() + 1, 0);
  comp_site_list_.clear();
  dmin2_ = dmin * dmin;
  dmax2_ = dmax * dmax;
  built_ = false;
  // The held sites per (filament, cylinder): positions along the cylinder in nm from bead c.
  std::vector<std::vector<std::vector<double>>> held(net.filaments.size());
  for (std::size_t f = 0; f < net.filaments.size(); ++f) held[f].resize(net.filaments[f].num_cylinders());
  for (const BindingSite& b : held_sites)
    held[b.filament][b.cylinder].push_back(b.position * cylinder_rest_length(net.filaments[b.filament], b.cylinder, ctx.mech));
  // Sites come in groups, one per cylinder, contiguous in sites_; every site of a group
  // lies on the segment between the group's first and last site.
  struct Group {
    std::uint32_t first, last, filament;  // sites [first, last)
    Vec3 a, b, centre;
    double half;
  };
  std::vector<Group> groups;
  filament_site_start_.push_back(0);
  for (std::size_t f = 0; f < net.filaments.size(); ++f) {
    const Filament& fil = net.filaments[f];
    const std::size_t nc = fil.num_cylinders();
    for (std::size_t c = 0; c < nc; ++c) {
      const auto first = static_cast<std::uint32_t>(sites_.size());
      const double l0 = cylinder_rest_length(fil, c, ctx.mech);
      // The minus-end cylinder of a longer filament grows at its minus end: its sites are
      // measured from its plus bead so that they stay put while it grows.
      const bool anchor_plus = c == 0 && nc > 1;
      for (std::int64_t k = 0; k < w.sites_per_cylinder; ++k) {
        const double d = (static_cast<double>(k) + 0.5) * spacing;
        if (d >= l0) break;
        const double from_c = anchor_plus ? l0 - d : d;
        bool taken = false;
        for (double h : held[f][c]) taken = taken || std::abs(h - from_c) < 0.5 * spacing;
        if (taken) continue;
        // Pairs may be built in the middle of a chemistry step (the NMIIA pairs, when the
        // first minifilament is freed), after minus-end cylinders were added or removed.
        sites_.push_back({static_cast<std::uint32_t>(f), static_cast<std::int32_t>(c) - ctx.cylinder_shift[f], d, anchor_plus});
        points_.push_back(site_position(net, {f, c, from_c / l0}));
      }
      const auto last = static_cast<std::uint32_t>(sites_.size());
      if (last > first) {
        const Vec3 a = points_[first], b = points_[last - 1];
        groups.push_back({first, last, static_cast<std::uint32_t>(f), a, b, 0.5 * (a + b), 0.5 * norm(b - a)});
      }
    }
    filament_site_start_.push_back(static_cast<std::uint32_t>(sites_.size()));
  }
  const std::size_t ns = sites_.size();
  site_valid_.assign(ns, true);
  if (by_sites_) {
    // Each site under every compartment within d_max / 2 of it (widened by the margin).
    const double reach = 0.5 * dmax * (1.0 + kPairMargin);
    std::vector<std::uint32_t> site_comps, site_comp_start{0}, touched;
    for (const Vec3& p : points_) {
      grid.compartments_in_box(p - Vec3{reach, reach, reach}, p + Vec3{reach, reach, reach}, touched);
      for (const std::uint32_t c : touched) site_comps.push_back(c), ++comp_site_start_[c + 1];
      site_comp_start.push_back(static_cast<std::uint32_t>(site_comps.size()));
    }
    for (std::size_t c = 0; c < grid.size(); ++c) comp_site_start_[c + 1] += comp_site_start_[c];
    comp_site_list_.resize(comp_site_start_[grid.size()]);
    std::vector<std::uint32_t> fill(comp_site_start_.begin(), comp_site_start_.end() - 1);
    for (std::uint32_t i = 0; i < ns; ++i)
      for (std::uint32_t q = site_comp_start[i]; q < site_comp_start[i + 1]; ++q) comp_site_list_[fill[site_comps[q]]++] = i;
    built_ = true;
    return;
  }
  // Two groups' site distances lie between their centres' distance minus their half-lengths
  // and the largest distance of their end points (the distance is convex along both
  // segments). A group pair whose bounds clear the window on one side by kPairMargin needs no
  // per-site test: its sites are all in (all_in) or all out (dropped), exactly as the tests
  // would find (the margin is far above the rounding of the positions). Group pairs are
  // found with a cell list of the centres over the box.
  double half_max = 0.0;
  for (const Group& g : groups) half_max = std::max(half_max, g.half);
  const double margin = kPairMargin * dmax;
  const double range = dmax + 2.0 * half_max + margin;
  std::vector<Vec3> centres;
  centres.reserve(groups.size());
  for (const Group& g : groups) centres.push_back(g.centre);
  const CellList cells(Vec3{0.0, 0.0, 0.0}, net.box, range, centres);
  // The midpoint of a site pair of two groups lies in the parallelogram spanned by the
  // midpoints of their end points; every compartment that box (widened by the margin) meets
  // may hold some. Exactly one: every midpoint is in it, and the pairs need no placing.
  auto compartments = [&](const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1, double m,
                          std::vector<std::uint32_t>& out) {
    const Vec3 c[4] = {0.5 * (a0 + b0), 0.5 * (a0 + b1), 0.5 * (a1 + b0), 0.5 * (a1 + b1)};
    Vec3 lo = c[0], hi = c[0];
    for (const Vec3& v : c)
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], v[d]);
        hi[d] = std::max(hi[d], v[d]);
      }
    grid.compartments_in_box(lo - Vec3{m, m, m}, hi + Vec3{m, m, m}, out);
  };
  const std::size_t ng = groups.size();
  for (std::size_t g = 0; g < ng; ++g) group_first_.push_back(groups[g].first);
  group_first_.push_back(static_cast<std::uint32_t>(ns));
  std::vector<std::uint32_t> touched;
  std::vector<std::uint32_t> gp_comp_start{0}, gp_comp;  // compartments of each group pair
  for (std::uint32_t g = 0; g < ng; ++g) {
    const Group& G = groups[g];
    cells.for_each_near(cells.cell_of(G.centre), [&](std::uint32_t h) {
      const Group& H = groups[h];
      if (h <= g || H.filament == G.filament) return;
      // Bounds from the centres (a site is within `half` of its group's centre): the segment
      // distance would discard a few more all-out group pairs, whose site pairs cost only
      // rejected draws, at the price of one per group pair (most of them, for the NMIIA
      // window in a contracted network).
      const double dc = norm(H.centre - G.centre), spread = G.half + H.half;
      const double lo = std::max(0.0, dc - spread);
      if (lo > dmax + margin || dc + spread < dmin - margin) return;
      const double hi = std::sqrt(std::max({norm2(H.a - G.a), norm2(H.b - G.a), norm2(H.a - G.b), norm2(H.b - G.b)}));
      if (hi < dmin - margin) return;
      compartments(G.a, G.b, H.a, H.b, margin, touched);
      group_pairs_.push_back({g, h, touched.size() == 1 ? touched[0] : kNoCompartment,
                              lo >= dmin + margin && hi <= dmax - margin});
      for (const std::uint32_t c : touched) ++comp_gp_start_[c + 1], gp_comp.push_back(c);
      gp_comp_start.push_back(static_cast<std::uint32_t>(gp_comp.size()));
    });
  }
  // Grouped by compartment, each in the order of the loops above (fixed by the positions
  // alone: deterministic).
  const std::size_t ncomp = grid.size();
  for (std::size_t c = 0; c < ncomp; ++c) comp_gp_start_[c + 1] += comp_gp_start_[c];
  comp_gp_list_.resize(comp_gp_start_[ncomp]);
  comp_weight_end_.resize(comp_gp_start_[ncomp]);
  {
    std::vector<std::uint32_t> fill(comp_gp_start_.begin(), comp_gp_start_.end() - 1);
    for (std::size_t k = 0; k < group_pairs_.size(); ++k)
      for (std::uint32_t q = gp_comp_start[k]; q < gp_comp_start[k + 1]; ++q)
        comp_gp_list_[fill[gp_comp[q]]++] = static_cast<std::uint32_t>(k);
  }
  std::uint64_t weight = 0;
  for (std::size_t q = 0; q < comp_gp_list_.size(); ++q) {
    const GroupPair& gp = group_pairs_[comp_gp_list_[q]];
    weight += static_cast<std::uint64_t>(group_first_[gp.g + 1] - group_first_[gp.g]) *
              (group_first_[gp.h + 1] - group_first_[gp.h]);
    comp_weight_end_[q] = weight;
  }
  built_ = true;
}

double BindingSitePairs::rate_weight(std::size_t c) const {
  if (!built_) return 0.0;
  if (!by_sites_) return static_cast<double>(weight(c));
  const double n = comp_site_start_[c + 1] - comp_site_start_[c];
  return 0.5 * n * n;
}

bool BindingSitePairs::in_window(std::uint32_t i, std::uint32_t j) const {
  const Vec3 d = points_[j] - points_[i];
  const double r2 = dot(d, d);
  return r2 >= dmin2_ && r2 <= dmax2_;
}

std::uint32_t BindingSitePairs::midpoint_compartment(const SiteContext& ctx, std::uint32_t i, std::uint32_t j) const {
  return static_cast<std::uint32_t>(ctx.grid.index_of(0.5 * (points_[std::min(i, j)] + points_[std::max(i, j)])));
}

std::uint32_t BindingSitePairs::pair_compartment(const SiteContext& ctx, const GroupPair& gp, std::uint32_t i,
                                                 std::uint32_t j) const {
  if (!gp.all_in && !in_window(i, j)) return kNoCompartment;
  return gp.comp != kNoCompartment ? gp.comp : midpoint_compartment(ctx, i, j);
}

std::uint32_t BindingSitePairs::site_pair_compartment(const SiteContext& ctx, std::uint32_t i, std::uint32_t j) const {
  if (sites_[i].filament == sites_[j].filament || !in_window(i, j)) return kNoCompartment;
  return midpoint_compartment(ctx, i, j);
}

std::optional<std::array<BindingSite, 2>> BindingSitePairs::draw(const SiteContext& ctx, std::mt19937_64& rng,
                                                                  std::size_t comp) {
  if (rate_weight(comp) == 0.0) throw std::logic_error("binding fired without candidate site pairs");
  std::uint32_t i = 0, j = 0;
  if (by_sites_) {
    // An ordered pair of the compartment's sites, uniform; the same tests.
    const std::uint32_t first = comp_site_start_[comp], n = comp_site_start_[comp + 1] - first;
    i = comp_site_list_[first + static_cast<std::uint32_t>(uniform_index(rng, n))];
    j = comp_site_list_[first + static_cast<std::uint32_t>(uniform_index(rng, n))];
    if (!site_valid_[i] || !site_valid_[j] || site_pair_compartment(ctx, i, j) != comp) return std::nullopt;
  } else {
    // One draw, uniform over the compartment's candidate pairs (a group pair with probability
    // proportional to its size); unless both sites are free, it is in the window and its
    // midpoint in this compartment, the event changes nothing (thinning).
    const std::uint32_t first = comp_gp_start_[comp], last = comp_gp_start_[comp + 1];
    const std::uint64_t base = first == 0 ? 0 : comp_weight_end_[first - 1];
    const std::uint64_t k = base + uniform_index(rng, weight(comp));
    const auto at = static_cast<std::size_t>(
        std::upper_bound(comp_weight_end_.begin() + first, comp_weight_end_.begin() + last, k) - comp_weight_end_.begin());
    const GroupPair& gp = group_pairs_[comp_gp_list_[at]];
    const std::uint64_t local = k - (at == 0 ? 0 : comp_weight_end_[at - 1]);
    const std::uint64_t nh = group_first_[gp.h + 1] - group_first_[gp.h];
    i = group_first_[gp.g] + static_cast<std::uint32_t>(local / nh);
    j = group_first_[gp.h] + static_cast<std::uint32_t>(local % nh);
    if (!site_valid_[i] || !site_valid_[j] || pair_compartment(ctx, gp, i, j) != comp) return std::nullopt;
  }
  const std::array<BindingSite, 2> taken{site_now(ctx, sites_[i]), site_now(ctx, sites_[j])};
  site_valid_[i] = false;
  site_valid_[j] = false;
  return taken;
}

void BindingSitePairs::invalidate_filament(const SiteContext& ctx, std::uint32_t f) {
  if (!built_) return;
  const Filament& fil = ctx.net.filaments[f];
  for (std::uint32_t i = filament_site_start_[f]; i < filament_site_start_[f + 1]; ++i) {
    if (!site_valid_[i]) continue;
    const Site& site = sites_[i];
    const std::int64_t c = static_cast<std::int64_t>(site.cylinder) + ctx.cylinder_shift[f];
    const bool gone = c < 0 || c >= static_cast<std::int64_t>(fil.num_cylinders()) ||
                      site.distance >= cylinder_rest_length(fil, static_cast<std::size_t>(c), ctx.mech);
    if (gone) site_valid_[i] = false;
  }
}

void BindingSitePairs::invalidate_near(const SiteContext& ctx, const BindingSite& b) {
  if (!built_) return;
  const double half = 0.5 * spacing_;
  const double l0 = cylinder_rest_length(ctx.net.filaments[b.filament], b.cylinder, ctx.mech);
  for (std::uint32_t i = filament_site_start_[b.filament]; i < filament_site_start_[b.filament + 1]; ++i) {
    if (!site_valid_[i]) continue;
    const Site& site = sites_[i];
    if (static_cast<std::int64_t>(site.cylinder) + ctx.cylinder_shift[b.filament] != static_cast<std::int64_t>(b.cylinder))
      continue;
    if (std::abs(site_now(ctx, site).position - b.position) * l0 < half) site_valid_[i] = false;
  }
}

std::vector<std::size_t> BindingSitePairs::free_pairs_by_compartment(const SiteContext& ctx) const {
  std::vector<std::size_t> n(ctx.grid.size(), 0);
  if (!built_) return n;
  auto count = [&](std::uint32_t c) {
    if (c != kNoCompartment) ++n[c];
  };
  if (by_sites_) {
    const auto ns = static_cast<std::uint32_t>(sites_.size());
    for (std::uint32_t i = 0; i < ns; ++i)
      for (std::uint32_t j = i + 1; j < ns; ++j)
        if (site_valid_[i] && site_valid_[j]) count(site_pair_compartment(ctx, i, j));
    return n;
  }
  // Each group pair once (it may be listed under several compartments).
  for (const GroupPair& gp : group_pairs_)
    for (std::uint32_t i = group_first_[gp.g]; i < group_first_[gp.g + 1]; ++i)
      for (std::uint32_t j = group_first_[gp.h]; j < group_first_[gp.h + 1]; ++j)
        if (site_valid_[i] && site_valid_[j]) count(pair_compartment(ctx, gp, i, j));
  return n;
}

}  // namespace cytoquake::sim

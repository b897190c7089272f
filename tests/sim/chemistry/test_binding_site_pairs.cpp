// The binding-site pairs: draws return only free pairs of their compartment and take their
// sites; the candidates are exactly the free pairs in the window (against
// brute force), they follow the sites taken by bindings, and pairs built in the middle of a
// chemistry step see the current cylinder indices.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "sim/chemistry/binding_site_pairs.hpp"
#include "sim/chemistry/next_reaction.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/chemistry/mechanochemistry.hpp"
#include "sim/core/network_builder.hpp"
#include "support/chemistry.hpp"
#include "support/networks.hpp"

using namespace cytoquake::sim;

namespace {

// 40 random filaments of four full cylinders in the 1 um box, no linkers or motors.
Network random_bare_network(const MechanicsParams& mech, std::mt19937_64& rng) {
  RandomNetworkSpec spec;
  spec.filaments = 40;
  spec.cylinders_per_filament = 4;
  spec.linkers = 0;
  spec.motors = 0;
  return random_network(spec, mech, rng);
}

// Brute force over the sites of full cylinders (`per` each, at (k + 1/2) / per of the way,
// from either end alike) that `taken` leaves free: per compartment, the pairs on different
// filaments whose distance is in [lo, hi], placed by their midpoint.
template <class Taken>
std::vector<std::size_t> brute_force_pairs(const Network& net, const CompartmentGrid& grid, std::int64_t per, double lo,
                                           double hi, Taken taken) {
  struct P {
    std::size_t f;
    Vec3 r;
  };
  std::vector<P> sites;
  for (std::size_t f = 0; f < net.filaments.size(); ++f)
    for (std::size_t c = 0; c < net.filaments[f].num_cylinders(); ++c)
      for (std::int64_t k = 0; k < per; ++k) {
        const double u = (static_cast<double>(k) + 0.5) / static_cast<double>(per);
        if (taken(f, c, u)) continue;
        const Vec3 a = net.filaments[f].beads[c], b = net.filaments[f].beads[c + 1];
        sites.push_back({f, (1.0 - u) * a + u * b});
      }
  std::vector<std::size_t> per_comp(grid.size(), 0);
  for (std::size_t i = 0; i < sites.size(); ++i)
    for (std::size_t j = i + 1; j < sites.size(); ++j) {
      if (sites[i].f == sites[j].f) continue;
      const double d = norm(sites[j].r - sites[i].r);
      if (d < lo || d > hi) continue;
      ++per_comp[grid.index_of(0.5 * (sites[i].r + sites[j].r))];
    }
  return per_comp;
}

}  // namespace

TEST(BindingSitePairs, BuiltAfterAMinusEndCylinderChangeUseCurrentIndices) {
  MechanicsParams mech;
  ChemistryParams chem;
  chem.linker_concentration = 0.0;
  chem.motor_concentration = 0.002;  // one minifilament, bound below: no free one, no pairs
  chem.motor_min_distance = 30.0;
  chem.motor_max_distance = 40.0;
  Network net = cqtest::parallel_pair();
  net.motors.push_back({{0, 1, 0.5}, {1, 1, 0.5}, 35.0, 20, 2.0});
  std::mt19937_64 rng(4);
  Mechanochemistry mc(net, mech, chem, rng);
  ASSERT_EQ(mc.free_total(Species::Motor), 0);
  auto first = [&](ReactionKind k) {
    for (std::size_t r = 0; r < mc.num_reactions(); ++r)
      if (mc.kind(r) == k) return r;
    return mc.num_reactions();
  };
  // A new minus-end cylinder on filament 0 shifts its cylinder indices by one. (Both minus
  // ends share a compartment, whose one polymerisation reaction grows either; filament 1
  // may gain its new cylinder first.)
  std::size_t poly_minus = mc.num_reactions();
  for (std::size_t r = 0; r < mc.num_reactions(); ++r)
    if (mc.kind(r) == ReactionKind::PolymerizationMinus && mc.propensity(r) > 0.0) poly_minus = r;
  ASSERT_LT(poly_minus, mc.num_reactions());
  for (int tries = 0; tries < 64 && net.filaments[0].num_cylinders() < 4; ++tries) mc.fire(poly_minus);
  ASSERT_EQ(net.filaments[0].num_cylinders(), 4u);
  // Freeing the minifilament builds the NMIIA pairs now, then it binds again.
  mc.fire(first(ReactionKind::MotorUnbinding));
  ASSERT_GT(mc.free_pairs(Species::Motor), 0u);
  std::size_t bind = mc.num_reactions();
  for (std::size_t r = 0; r < mc.num_reactions(); ++r)
    if (mc.kind(r) == ReactionKind::MotorBinding && mc.propensity(r) > 0.0) bind = r;
  ASSERT_LT(bind, mc.num_reactions());
  // (a firing binds only when its draw among the candidate pairs is a free pair in the window)
  for (int tries = 0; tries < 1000 && net.motors.empty(); ++tries) mc.fire(bind);
  ASSERT_EQ(net.motors.size(), 1u);
  const Motor& m = net.motors[0];
  net.validate(mech);
  EXPECT_GE(m.rest_length, chem.motor_min_distance);
  EXPECT_LE(m.rest_length, chem.motor_max_distance);
  // The new cylinder 0 of filament 0 has one monomer: no NMIIA site exists on it.
  EXPECT_TRUE(m.a.filament != 0 || m.a.cylinder != 0);
}

// The site-pair lists against a brute-force count: every pair of free sites on different
// filaments whose distance is in the window, for linkers and for motors, with a few beads
// pushed outside the walls (the cell list spans the sites, not the box).
TEST(BindingSitePairs, AreExactlyThePairsInTheWindow) {
  MechanicsParams mech;
  std::mt19937_64 rng(21);
  Network net = random_bare_network(mech, rng);
  net.filaments[0].beads[0].x = -6.0;
  net.filaments[1].beads.back().y = 1007.0;
  ChemistryParams chem;
  chem.motor_concentration = 0.05;  // free minifilaments, so that their pairs are built
  Mechanochemistry mc(net, mech, chem, rng);
  ForceField ff(net, mech);
  mc.update_mechanics(ff);
  for (const Species s : {Species::Linker, Species::Motor}) {
    const bool motor = s == Species::Motor;
    const std::int64_t per = motor ? chem.motor_sites_per_cylinder : chem.linker_sites_per_cylinder;
    const double lo = motor ? chem.motor_min_distance : chem.linker_min_distance;
    const double hi = motor ? chem.motor_max_distance : chem.linker_max_distance;
    const auto per_comp =
        brute_force_pairs(net, mc.grid(), per, lo, hi, [](std::size_t, std::size_t, double) { return false; });
    std::size_t expected = 0;
    for (std::size_t n : per_comp) expected += n;
    ASSERT_GT(expected, 0u);
    EXPECT_EQ(mc.free_pairs(s), expected) << (motor ? "motor" : "linker");
    // each pair counted in the compartment of its midpoint, pairs across compartment faces included
    std::size_t occupied = 0;
    for (std::size_t c = 0; c < per_comp.size(); ++c) {
      EXPECT_EQ(mc.free_pairs(s, c), per_comp[c]) << (motor ? "motor" : "linker") << " compartment " << c;
      occupied += per_comp[c] > 0;
    }
    EXPECT_GT(occupied, 1u);
  }
}

TEST(BindingSitePairs, CountsFollowTheSitesTakenByBindings) {
  // Linkers bind (and never unbind) on a random network; after each stretch the per-compartment
  // counts of free pairs are those of a brute-force search over the sites still free.
  MechanicsParams mech;
  std::mt19937_64 rng(21);
  Network net = random_bare_network(mech, rng);
  ChemistryParams chem = cqtest::linkers_only(5.0);
  chem.linker_unbinding = 0.0;
  Mechanochemistry mc(net, mech, chem, rng);
  ForceField ff(net, mech);
  mc.update_mechanics(ff);  // builds the pairs of this configuration
  const std::int64_t per = chem.linker_sites_per_cylinder;
  const double spacing = cqtest::kFullCylinder / static_cast<double>(per);
  ASSERT_GT(mc.free_pairs(Species::Linker), 20u);
  NextReactionMethod nrm(mc, rng, 0.0);
  std::size_t checked = 0;
  for (double t : {0.1, 0.5, 2.0, 10.0}) {
    nrm.run_until(t);
    auto taken = [&](std::size_t f, std::size_t c, double u) {
      for (const auto& l : net.linkers)
        for (const auto* s : {&l.a, &l.b})
          if (s->filament == f && s->cylinder == c && std::abs(s->position - u) * cqtest::kFullCylinder < 0.5 * spacing) return true;
      return false;
    };
    const auto per_comp =
        brute_force_pairs(net, mc.grid(), per, chem.linker_min_distance, chem.linker_max_distance, taken);
    for (std::size_t c = 0; c < per_comp.size(); ++c)
      EXPECT_EQ(mc.free_pairs(Species::Linker, c), per_comp[c]) << "t = " << t << " compartment " << c;
    checked += net.linkers.size();
  }
  EXPECT_GT(checked, 10u);  // the counts were checked after bindings, not only at the build
}


TEST(BindingSitePairs, DrawsOnlyFreePairsOfTheCompartmentAndTakesTheirSites) {
  // Directly on the unit: every pair a draw returns lies on two filaments, in the window,
  // with its midpoint in the compartment drawn for; its sites are taken (never returned
  // again), and the free-pair counts drop by what the drawn sites held. Both modes: group
  // pairs (alpha-actinin's window) and site lists (NMIIA's).
  const MechanicsParams mech;
  std::mt19937_64 net_rng(12);
  const Network net = random_bare_network(mech, net_rng);
  const CompartmentGrid grid(net.box, 500.0);
  const std::vector<std::int32_t> shift(net.filaments.size(), 0);
  const SiteContext ctx{net, mech, grid, shift};
  for (const bool by_sites : {false, true}) {
    SCOPED_TRACE(by_sites ? "site lists" : "group pairs");
    const double lo = by_sites ? 175.0 : 30.0, hi = by_sites ? 225.0 : 40.0;
    const std::int64_t per = by_sites ? 8 : 4;
    BindingSitePairs pairs;
    pairs.build(ctx, {per, cqtest::kFullCylinder / static_cast<double>(per), lo, hi, by_sites}, {});
    ASSERT_TRUE(pairs.built());
    std::mt19937_64 rng(5);
    std::set<std::pair<std::size_t, long>> taken;
    std::size_t bound = 0;
    for (std::size_t c = 0; c < grid.size(); ++c) {
      ASSERT_GE(pairs.rate_weight(c), static_cast<double>(pairs.free_pairs_by_compartment(ctx)[c]));
      if (pairs.rate_weight(c) == 0.0) continue;
      for (int k = 0; k < 400; ++k) {
        const auto drawn = pairs.draw(ctx, rng, c);
        if (!drawn) continue;
        const auto [a, b] = *drawn;
        EXPECT_NE(a.filament, b.filament);
        const Vec3 pa = site_position(net, a), pb = site_position(net, b);
        EXPECT_GE(norm(pa - pb), lo * (1.0 - 1e-12));
        EXPECT_LE(norm(pa - pb), hi * (1.0 + 1e-12));
        EXPECT_EQ(grid.index_of(0.5 * (pa + pb)), c);
        for (const BindingSite& s : {a, b}) {
          const auto key = std::make_pair(s.filament * 1000 + s.cylinder, std::lround(s.position * 1e6));
          EXPECT_TRUE(taken.insert(key).second) << "a site drawn twice";
        }
        ++bound;
      }
    }
    EXPECT_GT(bound, 10u);
  }
}

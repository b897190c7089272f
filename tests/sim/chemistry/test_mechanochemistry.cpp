// The mechanochemical reactions: binding windows and site occupancy, conservation of every
// species, the slip-bond unbinding law (statistically), motor walking steps, rates from the
// minimised tensions and loads, binding rates per valid pair and uniform choice, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "sim/chemistry/next_reaction.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/chemistry/mechanochemistry.hpp"
#include "sim/core/network_builder.hpp"
#include "sim/mechanics/pair_memo.hpp"
#include "sim/mechanics/terms/excluded_volume.hpp"
#include "sim/minimize/far_pair_model.hpp"
#include "support/chemistry.hpp"
#include "support/networks.hpp"

using namespace cytoquake::sim;

namespace {

void run_for(Mechanochemistry& chem, std::mt19937_64& rng, double t_end) {
  NextReactionMethod nrm(chem, rng, 0.0);
  nrm.run_until(t_end);
}

std::int64_t polymer_monomers(const Network& n) {
  std::int64_t m = 0;
  for (const auto& f : n.filaments)
    for (auto k : f.cylinder_monomers) m += k;
  return m;
}

}  // namespace

TEST(Mechanochemistry, LinkersBindOnlyInTheWindowAndOnePerSite) {
  MechanicsParams mech;
  Network net = cqtest::parallel_pair();
  ChemistryParams chem = cqtest::linkers_only(5.0);
  chem.linker_unbinding = 0.0;  // bindings are permanent: the pairs saturate
  std::mt19937_64 rng(11);
  Mechanochemistry mc(net, mech, chem, rng);
  const std::size_t pairs0 = mc.free_pairs(Species::Linker);
  EXPECT_GT(pairs0, 0u);
  run_for(mc, rng, 20.0);
  ASSERT_GT(net.linkers.size(), 0u);
  // 12 linker sites per filament: at most 12 linkers, each site used once.
  EXPECT_LE(net.linkers.size(), 12u);
  EXPECT_EQ(mc.free_pairs(Species::Linker), 0u);
  std::map<std::pair<std::size_t, std::size_t>, std::vector<double>> used;
  for (const auto& l : net.linkers) {
    EXPECT_NE(l.a.filament, l.b.filament);
    EXPECT_GE(l.rest_length, chem.linker_min_distance);
    EXPECT_LE(l.rest_length, chem.linker_max_distance);
    for (const auto* s : {&l.a, &l.b}) {
      for (double p : used[{s->filament, s->cylinder}]) EXPECT_GT(std::abs(p - s->position) * cqtest::kFullCylinder, 1.0);
      used[{s->filament, s->cylinder}].push_back(s->position);
      // Sites sit at (k + 1/2) of the spacing of 4 per cylinder.
      const double k = s->position * 4.0 - 0.5;
      EXPECT_NEAR(k, std::round(k), 1e-9);
    }
  }
  EXPECT_EQ(mc.free_total(Species::Linker) + static_cast<std::int64_t>(net.linkers.size()),
            std::llround(5.0 * copies_per_micromolar(500.0) * 8));
}

TEST(Mechanochemistry, NoBindingOutsideTheWindow) {
  MechanicsParams mech;
  Network net = cqtest::parallel_pair(60.0);  // farther apart than 40 nm everywhere
  std::mt19937_64 rng(3);
  Mechanochemistry mc(net, mech, cqtest::linkers_only(5.0), rng);
  EXPECT_EQ(mc.free_pairs(Species::Linker), 0u);
  run_for(mc, rng, 10.0);
  EXPECT_TRUE(net.linkers.empty());
}

TEST(Mechanochemistry, SlipBondUnbindingFollowsItsRate) {
  // 12 bound linkers at zero tension, no rebinding: each survives to t with e^{-k0 t}.
  MechanicsParams mech;
  ChemistryParams chem = cqtest::linkers_only(1.0);
  chem.linker_binding = 0.0;
  chem.linker_unbinding = 0.3;
  const double t = 2.0;
  std::int64_t survivors = 0, total = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    Network net = cqtest::parallel_pair();
    for (int k = 0; k < 12; ++k)
      net.linkers.push_back({{0, static_cast<std::size_t>(k / 4), (k % 4 + 0.5) / 4.0},
                             {1, static_cast<std::size_t>(k / 4), (k % 4 + 0.5) / 4.0},
                             35.0});
    std::mt19937_64 rng(seed);
    Mechanochemistry mc(net, mech, chem, rng);
    run_for(mc, rng, t);
    survivors += static_cast<std::int64_t>(net.linkers.size());
    total += 12;
  }
  const double p = std::exp(-chem.linker_unbinding * t);
  const double mean = p * static_cast<double>(total), sd = std::sqrt(static_cast<double>(total) * p * (1 - p));
  EXPECT_NEAR(static_cast<double>(survivors), mean, 4.0 * sd);
}

TEST(Mechanochemistry, EverySpeciesIsConservedAndDeterministic) {
  MechanicsParams mech;
  ChemistryParams chem;  // C33 defaults: actin, linkers and motors
  auto run = [&](std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    RandomNetworkSpec spec;
    spec.cylinders_per_filament = 1;
    spec.linkers = 0;
    spec.motors = 0;
    Network net = random_network(spec, mech, rng);
    Mechanochemistry mc(net, mech, chem, rng);
    const std::int64_t actin0 = mc.free_total(Species::Actin) + polymer_monomers(net);
    const std::int64_t linkers0 = mc.free_total(Species::Linker), motors0 = mc.free_total(Species::Motor);
    NextReactionMethod nrm(mc, rng, 0.0);
    for (int cycle = 0; cycle < 4; ++cycle) {
      nrm.run_until(0.05 * (cycle + 1));
      ForceField ff(net, mech);
      mc.update_mechanics(ff);
      const auto [a, b] = mc.refresh_range();
      for (std::size_t r = a; r < b; ++r) nrm.refresh(r);
      EXPECT_EQ(mc.free_total(Species::Actin) + polymer_monomers(net), actin0);
      EXPECT_EQ(mc.free_total(Species::Linker) + static_cast<std::int64_t>(net.linkers.size()), linkers0);
      EXPECT_EQ(mc.free_total(Species::Motor) + static_cast<std::int64_t>(net.motors.size()), motors0);
      net.validate(mech);
    }
    for (const auto& m : net.motors) {
      EXPECT_GE(m.heads_total, chem.motor_heads_min);
      EXPECT_LE(m.heads_total, chem.motor_heads_max);
      EXPECT_GE(m.rest_length, chem.motor_min_distance - 2 * mech.monomer_length);
      EXPECT_LE(m.rest_length, chem.motor_max_distance + 2 * mech.monomer_length);
    }
    return net;
  };
  const Network a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_GT(polymer_monomers(a), 50 * 20);  // it polymerised
}

TEST(Mechanochemistry, MotorsWalkOneSiteTowardsThePlusEnd) {
  MechanicsParams mech;
  ChemistryParams chem;
  chem.actin_concentration = 0.0;
  chem.depolymerization_plus = chem.depolymerization_minus = 0.0;
  chem.linker_concentration = 0.0;
  chem.motor_concentration = 0.002;  // one minifilament in the box
  chem.motor_min_distance = 30.0;    // a window that fits the pair of filaments
  chem.motor_max_distance = 40.0;
  Network net = cqtest::parallel_pair();
  std::mt19937_64 rng(21);
  Mechanochemistry mc(net, mech, chem, rng);
  ASSERT_EQ(mc.free_total(Species::Motor), 1);
  NextReactionMethod nrm(mc, rng, 0.0);
  const double spacing = cqtest::kFullCylinder / static_cast<double>(chem.motor_sites_per_cylinder);
  int walks = 0;
  for (int step = 0; step < 2000 && walks < 20; ++step) {
    const std::vector<Motor> before = net.motors;
    const std::size_t r = nrm.step();
    if (r >= mc.num_reactions()) break;
    const auto counts = mc.take_counts();
    if (counts[static_cast<std::size_t>(ReactionKind::MotorWalking)] == 0) continue;
    ASSERT_EQ(before.size(), 1u);
    ASSERT_EQ(net.motors.size(), 1u);
    ++walks;
    // Exactly one end moved, by one site spacing along +x (the plus direction).
    const double da = site_position(net, net.motors[0].a)[0] - site_position(net, before[0].a)[0];
    const double db = site_position(net, net.motors[0].b)[0] - site_position(net, before[0].b)[0];
    EXPECT_NEAR(std::max(da, db), spacing, 1e-9);
    EXPECT_NEAR(std::min(da, db), 0.0, 1e-9);
  }
  EXPECT_GT(walks, 0);
}

TEST(Mechanochemistry, DepolymerizationReturnsOnlyTheElementsItUnbinds) {
  MechanicsParams mech;
  Network net = cqtest::parallel_pair();
  // One linker on the plus-end cylinder's last site, one on the first cylinder, one motor
  // whose end sits near the plus tip of filament 0.
  net.linkers.push_back({{0, 2, 0.875}, {1, 2, 0.875}, 35.0});
  net.linkers.push_back({{0, 0, 0.125}, {1, 0, 0.125}, 35.0});
  ChemistryParams chem = cqtest::linkers_only(1.0);
  std::mt19937_64 rng(2);
  Mechanochemistry mc(net, mech, chem, rng);
  const std::int64_t free0 = mc.free_total(Species::Linker);
  std::size_t depoly_plus_0 = mc.num_reactions();
  for (std::size_t r = 0; r < mc.num_reactions(); ++r)
    if (mc.kind(r) == ReactionKind::DepolymerizationPlus) {
      depoly_plus_0 = r;  // the first one belongs to filament 0
      break;
    }
  ASSERT_LT(depoly_plus_0, mc.num_reactions());
  // The site at 17.5 monomers is lost when the cylinder goes from 18 to 17 monomers.
  for (int k = 0; k < 2; ++k) mc.fire(depoly_plus_0);
  EXPECT_EQ(net.linkers.size(), 2u);
  mc.fire(depoly_plus_0);
  ASSERT_EQ(net.linkers.size(), 1u);
  EXPECT_EQ(net.linkers[0].a.cylinder, 0u);
  EXPECT_EQ(mc.free_total(Species::Linker), free0 + 1);
  EXPECT_EQ(mc.take_counts()[static_cast<std::size_t>(ReactionKind::LinkerUnbinding)], 1);
  // The remaining linker's unbinding reaction is still live, the lost one's is not.
  std::size_t live = 0;
  for (std::size_t r = 0; r < mc.num_reactions(); ++r)
    if (mc.kind(r) == ReactionKind::LinkerUnbinding && mc.propensity(r) > 0.0) ++live;
  EXPECT_EQ(live, 1u);
  net.validate(mech);
}

TEST(Mechanochemistry, RatesFollowTheMinimizedTensionsAndLoads) {
  MechanicsParams mech;
  ChemistryParams chem;
  chem.motor_concentration = 0.0;
  // A filament whose plus end sits 1 nm from the wall x = 1000 nm, pointing into it; a
  // second one 60 nm away (beyond the excluded-volume cut-off), and a linker stretched by
  // 5 nm between them.
  Network net;
  net.box = {1000.0, 1000.0, 1000.0};
  net.filaments.push_back(cqtest::straight_filament({1000.0 - 1.0 - 2 * cqtest::kFullCylinder, 500.0, 500.0}, {1.0, 0.0, 0.0}, 2));
  net.filaments.push_back(cqtest::straight_filament({1000.0 - 1.0 - 2 * cqtest::kFullCylinder, 560.0, 500.0}, {1.0, 0.0, 0.0}, 2));
  net.assign_bead_ids();
  net.linkers.push_back({{0, 0, 0.125}, {1, 0, 0.125}, 55.0});  // sites 60 nm apart
  std::mt19937_64 rng(8);
  Mechanochemistry mc(net, mech, chem, rng);
  ForceField ff(net, mech);
  mc.update_mechanics(ff);
  // Reference rates: the unloaded polymerisation rate from the compartment's G-actin.
  const std::size_t comp = mc.grid().index_of(net.filaments[0].beads.back());
  const double unloaded = chem.polymerization_plus / copies_per_micromolar(chem.compartment_size) *
                          static_cast<double>(mc.copies(Species::Actin, comp));
  // The wall's force on the tip bead: eps_b / lambda exp(-d / lambda), straight against growth.
  const double load = mech.boundary_eps / mech.boundary_screening_length * std::exp(-1.0 / mech.boundary_screening_length);
  // Both plus ends lie 1 nm from the wall, in one compartment: its plus-end polymerisation
  // reaction sums their two (equal) ratchet factors; no other compartment has a plus end.
  ASSERT_EQ(mc.grid().index_of(net.filaments[1].beads.back()), comp);
  double poly_plus = 0.0, linker_unbind = -1.0;
  for (std::size_t r = 0; r < mc.num_reactions(); ++r) {
    if (mc.kind(r) == ReactionKind::PolymerizationPlus) poly_plus += mc.propensity(r);
    if (mc.kind(r) == ReactionKind::LinkerUnbinding && mc.propensity(r) > 0.0) linker_unbind = mc.propensity(r);
  }
  EXPECT_NEAR(poly_plus, 2.0 * unloaded * std::exp(-load / chem.ratchet_force), 1e-9 * unloaded);
  EXPECT_LT(poly_plus, 0.02 * unloaded);
  // Linker: T = K (l - l0) = 8 pN/nm x 5 nm = 40 pN, slip bond k0 exp(T / F0).
  EXPECT_NEAR(linker_unbind, chem.linker_unbinding * std::exp(40.0 / chem.linker_slip_force), 1e-9);
  EXPECT_NEAR(mc.linker_tensions()[0], 40.0, 1e-9);
}

TEST(Mechanochemistry, PolymerizationPicksTheEndByItsRatchetFactor) {
  // Two plus ends in one compartment, one unloaded (factor 1) and one under F0 ln 4 (factor
  // 1/4): the compartment's reaction has k / N_c * n * 1.25 and grows the loaded end in 1/5
  // of its firings. Each growth is undone by the filament's depolymerisation, so the ends
  // stay where they are.
  MechanicsParams mech;
  ChemistryParams chem;
  chem.linker_concentration = 0.0;
  chem.motor_concentration = 0.0;
  Network net = cqtest::parallel_pair();
  std::mt19937_64 rng(13);
  ChemistryState st;
  const CompartmentGrid grid(net.box, chem.compartment_size);
  st.copies = {std::vector<std::int64_t>(grid.size(), 1000), std::vector<std::int64_t>(grid.size(), 0),
               std::vector<std::int64_t>(grid.size(), 0)};
  st.end_load = {0.0, 0.0, 0.0, chem.ratchet_force * std::log(4.0)};  // [2 f + (minus, plus)]
  Mechanochemistry mc(net, mech, chem, rng, st);
  const std::size_t comp = grid.index_of(net.filaments[0].beads.back());
  ASSERT_EQ(grid.index_of(net.filaments[1].beads.back()), comp);
  std::size_t poly = mc.num_reactions();
  std::vector<std::size_t> depoly;
  double poly_total = 0.0;
  for (std::size_t r = 0; r < mc.num_reactions(); ++r) {
    if (mc.kind(r) == ReactionKind::PolymerizationPlus && mc.propensity(r) > 0.0) {
      EXPECT_EQ(poly, mc.num_reactions());  // one compartment holds the plus ends
      poly = r;
      poly_total += mc.propensity(r);
    }
    if (mc.kind(r) == ReactionKind::DepolymerizationPlus) depoly.push_back(r);  // by filament
  }
  ASSERT_LT(poly, mc.num_reactions());
  ASSERT_EQ(depoly.size(), 2u);
  const double per_end = chem.polymerization_plus / copies_per_micromolar(chem.compartment_size) * 1000.0;
  EXPECT_NEAR(poly_total, 1.25 * per_end, 1e-12 * per_end);
  const int firings = 4000;
  int loaded = 0;
  for (int k = 0; k < firings; ++k) {
    const std::int64_t before0 = polymer_monomers(net);
    const auto m1 = net.filaments[1].cylinder_monomers;
    mc.fire(poly);
    ASSERT_EQ(polymer_monomers(net), before0 + 1);
    const bool grew1 = net.filaments[1].cylinder_monomers != m1;
    loaded += grew1 ? 1 : 0;
    mc.fire(depoly[grew1 ? 1 : 0]);
    ASSERT_EQ(polymer_monomers(net), before0);
  }
  // Binomial(4000, 1/5): sd 25.3; 4 sd.
  EXPECT_NEAR(loaded, firings / 5.0, 4.0 * std::sqrt(firings * 0.2 * 0.8));
}

TEST(Mechanochemistry, ALayoutOneCheckpointKeepsTheSharedReactionsBudgets) {
  // Layout 1 had a jump reaction per neighbour and four reactions per filament: converted,
  // depolymerisation, binding and slot reactions keep their states, the others start afresh
  // with finite budgets at the checkpoint's time.
  MechanicsParams mech;
  ChemistryParams chem;
  Network net = cqtest::parallel_pair();
  net.linkers.push_back({{0, 1, 0.5}, {1, 1, 0.5}, 35.0});
  std::mt19937_64 rng(3);
  Mechanochemistry mc(net, mech, chem, rng);
  const CompartmentGrid& grid = mc.grid();
  std::size_t jumps = 0;
  for (std::size_t c = 0; c < grid.size(); ++c) jumps += grid.neighbors(c).size();
  jumps *= kNumSpecies;
  std::size_t shared = 0, first_shared = mc.num_reactions();
  for (std::size_t r = 0; r < mc.num_reactions(); ++r)
    if (mc.kind(r) != ReactionKind::Diffusion && mc.kind(r) != ReactionKind::PolymerizationPlus &&
        mc.kind(r) != ReactionKind::PolymerizationMinus && mc.kind(r) != ReactionKind::DepolymerizationPlus &&
        mc.kind(r) != ReactionKind::DepolymerizationMinus) {
      first_shared = std::min(first_shared, r);
      ++shared;
    }
  std::vector<ReactionState> old(jumps + 4 * net.filaments.size() + shared);
  for (std::size_t r = 0; r < old.size(); ++r) old[r] = {1000.0 + r, 7.0, 0.5 + r};
  const double t = 9.5;
  const auto s = mc.reactions_from_layout_1(old, t);
  ASSERT_EQ(s.size(), mc.num_reactions());
  std::size_t depoly_seen = 0;
  for (std::size_t r = 0; r < s.size(); ++r) {
    const ReactionKind k = mc.kind(r);
    if (k == ReactionKind::Diffusion || k == ReactionKind::PolymerizationPlus || k == ReactionKind::PolymerizationMinus) {
      EXPECT_TRUE(std::isfinite(s[r].budget) && s[r].budget >= 0.0 && s[r].budget < 100.0) << r;
      EXPECT_EQ(s[r].reference_time, t);
      EXPECT_EQ(s[r].propensity, mc.propensity(r));
    } else if (k == ReactionKind::DepolymerizationPlus || k == ReactionKind::DepolymerizationMinus) {
      // filament f's plus (old 4 f + 2) and minus (old 4 f + 3), in that order
      const std::size_t f = depoly_seen / 2, old_r = jumps + 4 * f + (k == ReactionKind::DepolymerizationPlus ? 2 : 3);
      EXPECT_EQ(s[r].budget, old[old_r].budget) << r;
      ++depoly_seen;
    } else {
      EXPECT_EQ(s[r].budget, old[jumps + 4 * net.filaments.size() + (r - first_shared)].budget) << r;
    }
  }
  EXPECT_EQ(depoly_seen, 2 * net.filaments.size());
  old.pop_back();
  EXPECT_THROW(mc.reactions_from_layout_1(old, t), std::invalid_argument);
}

namespace {

// Mean time of the first binding of species s over many runs from net0 (one compartment)
// against 1 / (k / (copies per uM) * free copies * valid pairs): the thinning's rejected
// draws must leave the rate per valid pair unchanged, and are not counted as bindings.
void check_first_binding_rate(Species s, const Network& net0, const ChemistryParams& chem, double k_bind) {
  const MechanicsParams mech;
  const double copies_per_uM = 602.214076 * 0.125;  // 1 uM in (500 nm)^3 = 0.125 fL
  const bool motor = s == Species::Motor;
  const auto bound = [&](const Network& n) { return motor ? n.motors.size() : n.linkers.size(); };
  const ReactionKind kind = motor ? ReactionKind::MotorBinding : ReactionKind::LinkerBinding;
  double sum_t = 0.0, rate = 0.0, candidates = 0.0;
  std::size_t valid = 0;
  const int kRuns = 4000;
  for (int run = 0; run < kRuns; ++run) {
    Network net = net0;
    std::mt19937_64 rng(5000 + static_cast<std::uint64_t>(run));
    Mechanochemistry mc(net, mech, chem, rng);
    if (run == 0) {
      valid = mc.free_pairs(s);
      candidates = mc.candidate_pairs(s, 0);
      rate = k_bind / copies_per_uM * static_cast<double>(mc.copies(s, 0)) * static_cast<double>(valid);
    }
    NextReactionMethod nrm(mc, rng, 0.0);
    std::array<std::int64_t, kNumReactionKinds> counts{};
    while (bound(net) == 0) {
      nrm.step();
      const auto c = mc.take_counts();
      for (std::size_t k = 0; k < c.size(); ++k) counts[k] += c[k];
    }
    EXPECT_EQ(counts[static_cast<std::size_t>(kind)], 1);
    sum_t += nrm.time();
  }
  ASSERT_GT(valid, 5u);
  ASSERT_GT(candidates, 1.5 * static_cast<double>(valid));  // many draws bind nothing
  const double mean = sum_t / kRuns, expect = 1.0 / rate;
  // standard error of the mean of kRuns exponentials: expect / sqrt(kRuns) (1.6%)
  EXPECT_NEAR(mean, expect, 4.0 * expect / std::sqrt(static_cast<double>(kRuns)))
      << valid << " valid of " << candidates << " candidate pairs";
}

}  // namespace

TEST(Mechanochemistry, BindingRateIsPerValidPairDespiteTheCandidates) {
  // alpha-actinin (group pairs): two parallel filaments whose candidate pairs include pairs
  // outside the window.
  const Network net = cqtest::two_straight_filaments(500.0, {100.0, 200.0, 250.0}, {130.0, 232.0, 250.0});
  ChemistryParams chem = cqtest::linkers_only(0.05);
  chem.linker_unbinding = 0.0;
  check_first_binding_rate(Species::Linker, net, chem, chem.linker_binding);
  // NMIIA (ordered pairs of the sites near the compartment): filaments 200 nm apart.
  const Network mnet = cqtest::two_straight_filaments(500.0, {100.0, 150.0, 250.0}, {140.0, 350.0, 250.0});
  ChemistryParams mchem = cqtest::linkers_only(0.0);
  mchem.motor_concentration = 0.05;
  check_first_binding_rate(Species::Motor, mnet, mchem,
                           0.5 * static_cast<double>(mchem.motor_heads_min + mchem.motor_heads_max) *
                               mchem.motor_head_binding);
}

TEST(Mechanochemistry, BindingChoosesUniformlyAmongThePairs) {
  // Two parallel filaments whose linker site pairs straddle the compartment face x = 500 nm:
  // the first binding of many independent runs is uniform over all pairs (chi-square).
  MechanicsParams mech;
  const Network net0 = cqtest::two_straight_filaments(1000.0, {420.0, 300.0, 300.0}, {420.0, 335.0, 300.0});
  ChemistryParams chem = cqtest::linkers_only(5.0);
  chem.linker_unbinding = 0.0;
  std::map<std::array<double, 4>, std::size_t> seen;
  std::size_t npairs = 0;
  const std::size_t kRuns = 6000;
  for (std::size_t run = 0; run < kRuns; ++run) {
    Network net = net0;
    std::mt19937_64 rng(1000 + run);
    Mechanochemistry mc(net, mech, chem, rng);
    npairs = mc.free_pairs(Species::Linker);
    NextReactionMethod nrm(mc, rng, 0.0);
    double t = 0.0;
    while (net.linkers.empty()) nrm.run_until(t += 0.01);
    const Linker& l = net.linkers.front();
    ++seen[{static_cast<double>(l.a.cylinder), l.a.position, static_cast<double>(l.b.cylinder), l.b.position}];
  }
  ASSERT_GT(npairs, 20u);
  EXPECT_EQ(seen.size(), npairs);  // every pair was chosen at some point, and no other
  const double expect = static_cast<double>(kRuns) / static_cast<double>(npairs);
  double chi2 = 0.0;
  for (const auto& [key, n] : seen) chi2 += (static_cast<double>(n) - expect) * (static_cast<double>(n) - expect) / expect;
  // npairs - 1 degrees of freedom (~33): the 0.1% quantile is about 64.
  EXPECT_LT(chi2, 70.0) << npairs << " pairs";
}

// The end loads read from an exact evaluation's pair results are the loads computed afresh,
// bit for bit; and they are read from there (a planted result is what the load shows).
TEST(Mechanochemistry, EndLoadsFromTheExactPairResults) {
  MechanicsParams mech;
  ChemistryParams chem;
  chem.motor_concentration = 0.0;
  // Filament 0's plus end 10 nm short of filament 1, which runs across it; filament 2 far away.
  Network net = cqtest::cubic_box(1000.0);
  net.filaments.push_back(cqtest::straight_filament({490.0 - 2 * cqtest::kFullCylinder, 500.0, 500.0}, {1, 0, 0}, 2));
  net.filaments.push_back(cqtest::straight_filament({500.0, 450.0, 497.0}, {0, 1, 0}, 2));
  net.filaments.push_back(cqtest::straight_filament({200.0, 200.0, 200.0}, {0, 0, 1}, 2));
  net.assign_bead_ids();
  auto loads = [&](const PairMemo* memo) {
    std::mt19937_64 rng(3);
    Mechanochemistry mc(net, mech, chem, rng);
    ForceField ff(net, mech);
    mc.update_mechanics(ff, memo);
    return mc.state().end_load;
  };
  const auto fresh = loads(nullptr);
  ASSERT_GT(fresh[1], 0.0);  // the plus end of filament 0 is pushed back
  ForceField ff(net, mech);
  const auto x = net.positions();
  PairMemo memo;
  FarPairModel(ff, x, 11.0, 5.0).store(memo);
  ASSERT_GT(memo.size(), 0u);
  const auto reused = loads(&memo);
  ASSERT_EQ(reused.size(), fresh.size());
  for (std::size_t i = 0; i < fresh.size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(reused[i]), std::bit_cast<std::uint64_t>(fresh[i])) << i;
  // Planted results for every pair (all touch an end): zero but for one pair of the tip,
  // whose gradient is then the tip's load (the walls are out of range).
  ff.update(x);
  const ExcludedVolume& ev = ff.excluded_volume();
  PairMemo planted;
  planted.begin(ev.num_elements());
  bool placed = false;
  for (std::size_t el = 0; el < ev.num_elements(); ++el) {
    const ElementBeads eb = ev.element_beads(el);
    PairMemo::Entry e{};
    e.y = PairMemo::coords_of(x, eb.index);
    for (std::size_t k = 0; k < 4; ++k) {
      if (eb.index[k] == 2 && !placed) {  // bead 2: filament 0's plus end
        e.grad[3 * k] = 7.5;  // a force of -7.5 pN along x: against growth
        placed = true;
      }
    }
    planted.add(e);
  }
  planted.commit();
  ASSERT_TRUE(placed);
  EXPECT_EQ(loads(&planted)[1], 7.5);
}

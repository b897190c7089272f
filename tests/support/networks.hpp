#pragma once
// The networks the tests build: the bundled files, straight filaments, and small random
// networks. One set for every test folder, so that a test's network is read in one place.
#include <cstdint>
#include <random>
#include <string>

#include "io/network_json.hpp"
#include "sim/core/network.hpp"
#include "sim/core/vec3.hpp"
#include "support/numerics.hpp"

namespace cqtest {

using cytoquake::sim::Filament;
using cytoquake::sim::Network;

/// A bundled network (data/networks/NAME), read with the parameters p.
inline cytoquake::io::NetworkDocument bundled_network(const std::string& name,
                                                      const cytoquake::sim::MechanicsParams& p = {}) {
  return cytoquake::io::read_network(std::string(CYTOQUAKE_DATA_DIR) + "/networks/" + name, p);
}

/// The bundled 50-filament network with every bead displaced by N(0, sigma^2) per coordinate
/// (nm), seeded.
inline Network perturbed_network50(std::uint64_t seed, double sigma) {
  auto doc = bundled_network("network50.json");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  for (auto& f : doc.network.filaments)
    for (auto& b : f.beads) b += Vec3{n(rng), n(rng), n(rng)};
  return doc.network;
}

/// An empty network in a cubic box of the given side, nm.
inline Network cubic_box(double side) {
  Network n;
  n.box = {side, side, side};
  return n;
}

/// A straight filament of `cylinders` cylinders of `length` nm each (`monomers` monomers of
/// rest length each) from `start` along the unit vector `dir`.
inline Filament straight_filament(Vec3 start, Vec3 dir, std::size_t cylinders, double length = 54.0,
                                  std::int64_t monomers = 20) {
  Filament f;
  for (std::size_t i = 0; i <= cylinders; ++i) f.beads.push_back(start + (static_cast<double>(i) * length) * dir);
  f.cylinder_monomers.assign(cylinders, monomers);
  return f;
}

/// Two straight filaments of `cylinders` full cylinders along +x from a and from b, in a
/// cubic box of the given side (nm), with bead ids.
inline Network two_straight_filaments(double side, Vec3 a, Vec3 b, std::size_t cylinders = 3) {
  Network n = cubic_box(side);
  n.filaments.push_back(straight_filament(a, {1.0, 0.0, 0.0}, cylinders));
  n.filaments.push_back(straight_filament(b, {1.0, 0.0, 0.0}, cylinders));
  n.assign_bead_ids();
  return n;
}

/// Two parallel filaments of three full cylinders, `separation` nm apart (35 nm: inside the
/// alpha-actinin window), in a 1 um box, with bead ids.
inline Network parallel_pair(double separation = 35.0) {
  return two_straight_filaments(1000.0, {300.0, 500.0, 500.0}, {300.0, 500.0 + separation, 500.0});
}

/// A small random network in the middle of a 1 um box: three wiggly filaments of four
/// cylinders (rest lengths 51.3-54 nm, lengths near 52 nm), two linkers, two motors; bead
/// positions jittered so that no term sits at a special point.
inline Network random_small_network(std::mt19937_64& rng) {
  Network net = cubic_box(1000.0);
  std::normal_distribution<double> jitter(0.0, 3.0);
  const Vec3 starts[3] = {{400, 420, 500}, {430, 380, 520}, {380, 450, 470}};
  const Vec3 dirs[3] = {{1, 0.1, 0}, {0.2, 1, 0.1}, {0.1, -0.2, 1}};
  for (int f = 0; f < 3; ++f) {
    const Vec3 d = (1.0 / cytoquake::sim::norm(dirs[f])) * dirs[f];
    Filament fil = straight_filament(starts[f], d, 4, 52.0);
    for (auto& b : fil.beads) b += Vec3{jitter(rng), jitter(rng), jitter(rng)};
    fil.cylinder_monomers = {20, 19, 20, 18};
    net.filaments.push_back(fil);
  }
  net.linkers.push_back({{0, 1, 0.25}, {1, 0, 0.75}, 33.0});
  net.linkers.push_back({{1, 2, 0.5}, {2, 1, 0.125}, 38.0});
  net.motors.push_back({{0, 3, 0.9}, {2, 3, 0.3}, 190.0, 20, 6.3});
  net.motors.push_back({{1, 3, 0.1}, {0, 0, 0.6}, 210.0, 17, 2.5});
  return net;
}

/// n straight filaments of two full cylinders, starting uniformly in the middle half of a
/// cubic box of the given side (nm), in random directions.
inline Network random_two_cylinder_filaments(int n, double side, std::mt19937_64& rng) {
  Network net = cubic_box(side);
  std::uniform_real_distribution<double> pos(side / 4.0, 3.0 * side / 4.0);
  for (int f = 0; f < n; ++f) {
    const Vec3 s{pos(rng), pos(rng), pos(rng)};
    net.filaments.push_back(straight_filament(s, random_unit(rng), 2));
  }
  return net;
}

}  // namespace cqtest

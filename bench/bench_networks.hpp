#pragma once
// The benchmark networks: the bundled 50-filament network, and networks 10x and 100x larger
// at the same density (500 / 5,000 filaments in boxes of 10^(1/3) / 100^(1/3) um per side,
// with 6 linkers and 1 motor per 5 filaments like the bundled one), generated with a fixed seed.
#include <cmath>
#include <map>
#include <random>
#include <string>

#include "io/network_json.hpp"
#include "sim/core/network_builder.hpp"

namespace cqbench {

inline constexpr std::uint64_t kSeed = 2026;

inline const cytoquake::sim::Network& network(int scale) {
  static std::map<int, cytoquake::sim::Network> cache;
  auto it = cache.find(scale);
  if (it != cache.end()) return it->second;
  cytoquake::sim::Network net;
  if (scale == 1) {
    net = cytoquake::io::read_network(std::string(CYTOQUAKE_DATA_DIR) + "/networks/network50.json", {}).network;
  } else {
    cytoquake::sim::RandomNetworkSpec spec;
    const double side = 1000.0 * std::cbrt(static_cast<double>(scale));
    spec.box = {side, side, side};
    spec.filaments = 50 * static_cast<std::size_t>(scale);
    spec.linkers = 60 * static_cast<std::size_t>(scale);
    spec.motors = 10 * static_cast<std::size_t>(scale);
    std::mt19937_64 rng(kSeed);
    net = cytoquake::sim::random_network(spec, {}, rng);
  }
  return cache.emplace(scale, std::move(net)).first->second;
}

}  // namespace cqbench

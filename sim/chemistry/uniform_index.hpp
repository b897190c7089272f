#pragma once
// Uniform integers and reals from the simulation's engine, reproducible on every platform.
#include <cstdint>
#include <random>

namespace cytoquake::sim {

/// Uniform integer in [0, n) from the raw engine output by rejection: platform-independent
/// (std::uniform_int_distribution is not specified exactly). Throws std::invalid_argument
/// for n = 0.
std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t n);

/// Uniform double in [0, 1) from the top 53 bits of one raw engine output.
double unit_uniform(std::mt19937_64& rng);

}  // namespace cytoquake::sim

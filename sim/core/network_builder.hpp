#pragma once
// Reproducible random networks for tests, benchmarks and the bundled examples: semiflexible
// filaments of full cylinders placed without overlap inside the box, with linkers and
// motors bound between sites of different filaments whose distance lies in each species'
// binding window. Every bound element starts at its rest length (l0 = distance at binding).
// The RNG is passed in; nothing here touches global state.
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>

#include "sim/core/network.hpp"
#include "sim/core/mechanics_params.hpp"

namespace cytoquake::sim {

struct RandomNetworkSpec {
  std::array<double, 3> box{1000.0, 1000.0, 1000.0};  ///< nm
  std::size_t filaments = 50;
  std::size_t cylinders_per_filament = 10;  ///< full cylinders (cylinder_monomers each)
  double hinge_angle_sd = 0.2;              ///< rad, standard deviation of each hinge's deflection
  double wall_margin = 20.0;                ///< nm, beads keep this far from every wall
  double min_separation = 10.0;             ///< nm, between cylinders of different filaments
  std::size_t linkers = 60;
  std::size_t motors = 10;
  double linker_min_distance = 30.0;  ///< nm, alpha-actinin binding window
  double linker_max_distance = 40.0;  ///< nm
  double motor_min_distance = 175.0;  ///< nm, NMIIA binding window
  double motor_max_distance = 225.0;  ///< nm
  std::int64_t linker_sites_per_cylinder = 4;
  std::int64_t motor_sites_per_cylinder = 8;
  std::int64_t motor_heads_min = 15;
  std::int64_t motor_heads_max = 25;
  /// Zero-force duty ratio rho = k_head,bind / (k0_head,unbind + k_head,bind) = 0.2 / 1.9;
  /// heads_bound = rho * heads_total.
  double motor_duty_ratio = 0.2 / 1.9;
  std::size_t max_attempts = 100000;  ///< placement attempts before giving up
};

/// Builds the network; throws std::runtime_error when the filaments, linkers or motors
/// cannot be placed within max_attempts.
Network random_network(const RandomNetworkSpec& spec, const MechanicsParams& params, std::mt19937_64& rng);

}  // namespace cytoquake::sim

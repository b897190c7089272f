// libFuzzer target: the network JSON reader (io/network_json.hpp) on arbitrary bytes. Every
// input must either parse into a network whose energy is finite or throw FormatError; any
// other exception, a crash, a sanitizer report or a non-finite energy is a finding.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/format_error.hpp"
#include "io/network_json.hpp"
#include "sim/mechanics/force_field.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const cytoquake::sim::MechanicsParams params;
  try {
    const auto doc = cytoquake::io::parse_network(text, params, "fuzz.json");
    cytoquake::sim::ForceField ff(doc.network, params);
    const double u = ff.energy(doc.network.positions());
    if (!std::isfinite(u)) std::abort();  // a validated network must have a finite energy
  } catch (const cytoquake::io::FormatError&) {
  }
  return 0;
}

// libFuzzer target: the condition / parameter TOML reader (io/config_toml.hpp). Every input
// must either give parameters that pass SimulationParams::validate() or its FormatError /
// ParamError; then the memory estimate must be a finite number.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/config_toml.hpp"
#include "io/format_error.hpp"
#include "sim/run/memory_estimate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto c = cytoquake::io::parse_config(text, "fuzz.toml");
    const cytoquake::sim::SimulationParams p{c.mechanics, c.minimizer, c.chemistry, c.run};
    p.validate();
    if (!std::isfinite(cytoquake::sim::estimate_memory(p).bytes)) std::abort();
  } catch (const cytoquake::io::FormatError&) {
  } catch (const cytoquake::sim::ParamError&) {
  }
  return 0;
}

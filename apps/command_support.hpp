#pragma once
// Helpers the commands share: the parameter file, output files that must not be clobbered,
// and number formatting.
#include <cmath>
#include <ostream>
#include <string>

#include "io/config_toml.hpp"

namespace cytoquake::app {

/// The parameter file, or the defaults for an empty path.
io::Config load_config(const std::string& path);
/// Checked before any work: an existing output needs --force, and its directory must exist.
void refuse_overwrite(const std::string& path, bool force);
/// v in fixed notation with prec decimals; "n/a" for NaN.
std::string fixed(double v, int prec = 6);

/// Streams a value that may be undefined: "n/a" for NaN, else v in the stream's format.
struct OrNa {
  double v;
};
inline std::ostream& operator<<(std::ostream& os, OrNa x) {
  if (std::isnan(x.v)) return os << "n/a";
  return os << x.v;
}
inline OrNa or_na(double v) { return {v}; }

}  // namespace cytoquake::app

#pragma once
// Helpers the commands share: the parameter file, output files that must not be clobbered,
// and number formatting.
#include <string>

#include "io/config_toml.hpp"

namespace cytoquake::app {

/// The parameter file, or the defaults for an empty path.
io::Config load_config(const std::string& path);
/// Checked before any work: an existing output needs --force, and its directory must exist.
void refuse_overwrite(const std::string& path, bool force);
/// v in fixed notation with prec decimals.
std::string fixed(double v, int prec = 6);

}  // namespace cytoquake::app

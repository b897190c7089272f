#pragma once
// The parameter file (TOML). Sections and keys are the params structs and their fields;
// every key is optional (absent: the default). An unknown section or key, a wrong type or
// an out-of-range value is a FormatError naming the file, the key, its line and the range.
#include <string>

#include "sim/chemistry/chemistry_params.hpp"
#include "sim/core/mechanics_params.hpp"
#include "sim/minimize/minimizer_params.hpp"
#include "sim/run/run_params.hpp"

namespace cytoquake::io {

struct Config {
  sim::MechanicsParams mechanics;
  sim::MinimizerParams minimizer;
  sim::ChemistryParams chemistry;
  sim::RunParams run;
};

Config parse_config(const std::string& text, const std::string& source);
Config read_config(const std::string& path);
/// The configuration as a TOML document (every key, full precision), for provenance.
std::string format_config(const Config& c);

}  // namespace cytoquake::io

#pragma once
// The parameter file (TOML). Sections and keys are the params structs and their fields;
// every key is optional (absent: the default). An unknown section or key, a wrong type or
// an out-of-range value is a FormatError naming the file, the key, its line and the range.
#include <string>
#include <utility>
#include <vector>

#include "analysis/observables_params.hpp"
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
  analysis::ObservablesParams observables;  ///< the per-cycle observables (run files of version >= 8)
};

struct ConfigOptions {
  /// Accept 0 and 1 for a boolean key: run files of format version 5 and older stored
  /// minimizer.preconditioner_cross_links as an integer (io/run_file.hpp). Condition files
  /// need true or false.
  bool integer_booleans = false;
  /// Overrides "section.key=VALUE" (`simulate --set`), applied over the file's keys before
  /// any check: VALUE is a TOML value (0.05, 3, true), read as a string when it is not one.
  /// An override of an unknown section or key, or with a malformed entry, is a FormatError
  /// naming the override.
  std::vector<std::string> overrides;
};

Config parse_config(const std::string& text, const std::string& source, const ConfigOptions& options = {});
Config read_config(const std::string& path, const ConfigOptions& options = {});
/// The configuration as a TOML document (every key, full precision), for provenance.
std::string format_config(const Config& c);
/// Every numeric and boolean key as "section.key" -> value (booleans 0 or 1): for comparing
/// and tabulating configurations.
std::vector<std::pair<std::string, double>> numeric_parameters(const Config& c);
/// Every key at its default with its unit and valid values as comments: a condition file
/// to start from (`cytoquake params`; docs/parameters.md quotes it).
std::string describe_config_keys();
/// A Markdown table of every numeric key: its valid range, unit and why the range ends there.
std::string describe_config_bounds();

}  // namespace cytoquake::io

#include "io/config_toml.hpp"

#include <algorithm>

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/format_error.hpp"

namespace cytoquake::io {

namespace {

std::string type_name(const toml::node& n) {
  std::ostringstream os;
  os << n.type();
  return os.str();
}

// "FILE:LINE", or the override a value came from (`--set section.key=VALUE`, a source of one line).
std::string at(const std::string& source, const toml::source_region& r) {
  if (source.starts_with("--set ")) return source;
  return source + ":" + std::to_string(r.begin.line);
}

template <class P>
void read_section(const toml::table& tbl, const std::string& section, P& p, std::span<const sim::ParamField<P>> fields,
                  const std::string& source, const ConfigOptions& options) {
  for (const auto& [key, node] : tbl) {
    const std::string k(key.str());
    const sim::ParamField<P>* field = nullptr;
    for (const auto& f : fields)
      if (f.key == k) field = &f;
    const std::string where = at(source, node.source()) + ": " + section + "." + k;
    if (!field) {
      std::string list;
      for (const auto& f : fields) list += std::string(list.empty() ? "" : ", ") + std::string(f.key);
      throw FormatError(where + ": unknown key (valid keys in [" + section + "]: " + list + ")");
    }
    if (auto* b = std::get_if<bool P::*>(&field->member)) {
      if (auto v = node.as_boolean()) {
        p.**b = v->get();
      } else if (auto i = node.as_integer(); i && options.integer_booleans && (i->get() == 0 || i->get() == 1)) {
        p.**b = i->get() == 1;
      } else {
        throw FormatError(where + ": must be a boolean (true or false), found " + type_name(node));
      }
      continue;
    }
    std::string range = field->range.describe();
    if (!field->unit.empty()) range.append(" ").append(field->unit);
    double value = 0.0;
    if (auto* m = std::get_if<double P::*>(&field->member)) {
      if (auto v = node.as_floating_point())
        value = v->get();
      else if (auto i = node.as_integer())
        value = static_cast<double>(i->get());
      else
        throw FormatError(where + ": must be a number in " + range + ", found " + type_name(node));
      if (!field->range.contains(value))
        throw FormatError(where + " = " + sim::shortest(value) + " is outside its valid range " + range);
      p.** m = value;
    } else {
      auto* i = node.as_integer();
      if (!i) throw FormatError(where + ": must be an integer in " + range + ", found " + type_name(node));
      if (!field->range.contains_integer(i->get()))
        throw FormatError(where + " = " + std::to_string(i->get()) + " is outside its valid range " + range);
      p.*std::get<std::int64_t P::*>(field->member) = i->get();
    }
  }
}

// Each key with its value; the unit as a comment, and with `ranges` the valid values too.
template <class P>
void write_section(std::ostringstream& os, const std::string& section, const P& p,
                   std::span<const sim::ParamField<P>> fields, bool ranges = false) {
  os << "[" << section << "]\n";
  os.precision(17);
  for (const auto& f : fields) {
    os << f.key << " = ";
    if (auto* b = std::get_if<bool P::*>(&f.member)) {
      os << (p.**b ? "true" : "false");
    } else if (auto* m = std::get_if<double P::*>(&f.member)) {
      // The shortest text that reads back as the same double, always a TOML float (with a
      // '.' or an exponent).
      char buf[32];
      const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, p.**m);
      std::string s(buf, ec == std::errc() ? end : buf);
      if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
      os << s;
    } else {
      os << p.*std::get<std::int64_t P::*>(f.member);
    }
    if (ranges) {
      const bool boolean = std::holds_alternative<bool P::*>(f.member);
      const bool integral = std::holds_alternative<std::int64_t P::*>(f.member);
      os << "  # " << (f.unit.empty() ? "" : std::string(f.unit) + ", ");
      if (boolean) os << "true or false";
      else os << (integral ? "integer in " : "") << f.range.describe();
    } else if (!f.unit.empty()) {
      os << "  # " << f.unit;
    }
    os << "\n";
  }
}

}  // namespace

namespace {

constexpr const char* kSections[] = {"mechanics", "minimizer", "chemistry", "run", "observables"};

void read_sections(const toml::table& root, const std::string& source, const ConfigOptions& options, Config& c) {
  for (const auto& [key, node] : root) {
    const std::string k(key.str());
    const auto* tbl = node.as_table();
    const std::string where = at(source, node.source()) + ": " + k;
    if (std::find(std::begin(kSections), std::end(kSections), k) == std::end(kSections))
      throw FormatError(where + ": unknown section (valid sections: mechanics, minimizer, chemistry, run, observables)");
    if (!tbl) throw FormatError(where + ": must be a table ([" + k + "])");
    if (k == "mechanics")
      read_section<sim::MechanicsParams>(*tbl, k, c.mechanics, sim::MechanicsParams::fields(), source, options);
    else if (k == "minimizer")
      read_section<sim::MinimizerParams>(*tbl, k, c.minimizer, sim::MinimizerParams::fields(), source, options);
    else if (k == "chemistry")
      read_section<sim::ChemistryParams>(*tbl, k, c.chemistry, sim::ChemistryParams::fields(), source, options);
    else if (k == "run")
      read_section<sim::RunParams>(*tbl, k, c.run, sim::RunParams::fields(), source, options);
    else
      read_section<analysis::ObservablesParams>(*tbl, k, c.observables, analysis::ObservablesParams::fields(), source,
                                                options);
  }
}

// "section.key=VALUE" as a one-key document read over the file's values, so that a wrong
// key, type or range is reported against the override.
void apply_override(const std::string& entry, const ConfigOptions& options, Config& c) {
  const std::string name = "--set " + entry;
  const auto eq = entry.find('=');
  const auto dot = entry.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 || dot + 1 == eq)
    throw FormatError(name + ": an override is section.key=VALUE (e.g. minimizer.force_tolerance=0.5)");
  const std::string section = entry.substr(0, dot), key = entry.substr(dot + 1, eq - dot - 1),
                    value = entry.substr(eq + 1);
  if (key.find_first_of(" \t.[]\"=") != std::string::npos)
    throw FormatError(name + ": '" + key + "' is not a key name");
  toml::table doc;
  try {
    doc = toml::parse("[" + section + "]\n" + key + " = " + value, name);
  } catch (const toml::parse_error&) {
    std::ostringstream quoted;  // not a TOML value: the text itself, as a TOML string
    quoted << toml::value<std::string>(value);
    try {
      doc = toml::parse("[" + section + "]\n" + key + " = " + quoted.str(), name);
    } catch (const toml::parse_error& e) {
      throw FormatError(name + ": invalid: " + std::string(e.description()));
    }
  }
  read_sections(doc, name, options, c);
}

}  // namespace

Config parse_config(const std::string& text, const std::string& source, const ConfigOptions& options) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw FormatError(at(source, e.source()) + ": invalid TOML: " + std::string(e.description()));
  }
  Config c;
  read_sections(root, source, options, c);
  for (const std::string& o : options.overrides) apply_override(o, options, c);
  // Relations between keys (min <= max windows), reported with the file name.
  try {
    c.chemistry.validate();
  } catch (const sim::ParamError& e) {
    throw FormatError(source + ": " + e.what());
  }
  return c;
}

Config read_config(const std::string& path, const ConfigOptions& options) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::runtime_error& e) {
    throw FormatError(e.what());
  }
  return parse_config(text, path, options);
}

namespace {

template <class P>
void numeric_section(std::vector<std::pair<std::string, double>>& out, const std::string& section, const P& p,
                     std::span<const sim::ParamField<P>> fields) {
  for (const auto& f : fields) {
    double v = 0.0;
    if (auto* b = std::get_if<bool P::*>(&f.member)) v = p.**b ? 1.0 : 0.0;
    else if (auto* m = std::get_if<double P::*>(&f.member)) v = p.**m;
    else v = static_cast<double>(p.*std::get<std::int64_t P::*>(f.member));
    out.emplace_back(section + "." + std::string(f.key), v);
  }
}

}  // namespace

std::vector<std::pair<std::string, double>> numeric_parameters(const Config& c) {
  std::vector<std::pair<std::string, double>> out;
  numeric_section<sim::MechanicsParams>(out, "mechanics", c.mechanics, sim::MechanicsParams::fields());
  numeric_section<sim::MinimizerParams>(out, "minimizer", c.minimizer, sim::MinimizerParams::fields());
  numeric_section<sim::ChemistryParams>(out, "chemistry", c.chemistry, sim::ChemistryParams::fields());
  numeric_section<sim::RunParams>(out, "run", c.run, sim::RunParams::fields());
  numeric_section<analysis::ObservablesParams>(out, "observables", c.observables, analysis::ObservablesParams::fields());
  return out;
}

std::string describe_config_keys() {
  const Config c;
  std::ostringstream os;
  write_section<sim::MechanicsParams>(os, "mechanics", c.mechanics, sim::MechanicsParams::fields(), true);
  os << "\n";
  write_section<sim::MinimizerParams>(os, "minimizer", c.minimizer, sim::MinimizerParams::fields(), true);
  os << "\n";
  write_section<sim::ChemistryParams>(os, "chemistry", c.chemistry, sim::ChemistryParams::fields(), true);
  os << "\n";
  write_section<sim::RunParams>(os, "run", c.run, sim::RunParams::fields(), true);
  os << "\n";
  write_section<analysis::ObservablesParams>(os, "observables", c.observables, analysis::ObservablesParams::fields(),
                                             true);
  return os.str();
}

namespace {
template <class P>
void write_bounds(std::ostringstream& os, const std::string& section, std::span<const sim::ParamField<P>> fields) {
  for (const auto& f : fields) {
    if (std::holds_alternative<bool P::*>(f.member)) continue;
    const bool integral = std::holds_alternative<std::int64_t P::*>(f.member);
    os << "| `" << section << "." << f.key << "` | " << (integral ? "integer in " : "") << f.range.describe()
       << (f.unit.empty() ? "" : " " + std::string(f.unit)) << " | " << f.bound_reason << " |\n";
  }
}
}  // namespace

std::string describe_config_bounds() {
  std::ostringstream os;
  os << "| key | valid values | why the range ends there |\n| --- | --- | --- |\n";
  write_bounds<sim::MechanicsParams>(os, "mechanics", sim::MechanicsParams::fields());
  write_bounds<sim::MinimizerParams>(os, "minimizer", sim::MinimizerParams::fields());
  write_bounds<sim::ChemistryParams>(os, "chemistry", sim::ChemistryParams::fields());
  write_bounds<sim::RunParams>(os, "run", sim::RunParams::fields());
  write_bounds<analysis::ObservablesParams>(os, "observables", analysis::ObservablesParams::fields());
  return os.str();
}

std::string format_config(const Config& c) {
  std::ostringstream os;
  write_section<sim::MechanicsParams>(os, "mechanics", c.mechanics, sim::MechanicsParams::fields());
  os << "\n";
  write_section<sim::MinimizerParams>(os, "minimizer", c.minimizer, sim::MinimizerParams::fields());
  os << "\n";
  write_section<sim::ChemistryParams>(os, "chemistry", c.chemistry, sim::ChemistryParams::fields());
  os << "\n";
  write_section<sim::RunParams>(os, "run", c.run, sim::RunParams::fields());
  os << "\n";
  write_section<analysis::ObservablesParams>(os, "observables", c.observables, analysis::ObservablesParams::fields());
  return os.str();
}

}  // namespace cytoquake::io

#include "io/run_file.hpp"

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "io/bounded_json.hpp"
#include "io/format_error.hpp"
#include "io/network_json.hpp"
#include "sim/core/tensions.hpp"

namespace cytoquake::io {

namespace {

using nlohmann::json;
// Version 2: the NRM state in reaction layout 2 (sim::Mechanochemistry::kReactionLayout);
// version 1 (layout 1) is read and converted when the simulation is restored.
constexpr std::int64_t kCheckpointVersion = 2;

// The per-term energy columns: every term the force field can have, in its order.
const std::vector<std::string>& term_names() {
  static const std::vector<std::string> names{"stretching", "bending", "linker", "motor", "excluded_volume", "boundary"};
  return names;
}

Column f64(std::string name, std::string unit) { return {std::move(name), ColumnType::Float64, std::move(unit)}; }
Column i64(std::string name) { return {std::move(name), ColumnType::Int64, ""}; }

}  // namespace

namespace {

// One column of /stability: its type, unit and the first version that has it.
struct StabilityColumn {
  const char* name;
  ColumnType type;
  const char* unit;
  std::int64_t since;
  bool array;
};

constexpr ColumnType F = ColumnType::Float64, I = ColumnType::Int64;

// In schema order. Version 7 made n_unstable/n_soft/n_stiff whole-spectrum counts and the
// spacing statistics per component, keeping the earlier meanings under new names
// (stability_renamed_before_v7).
const std::vector<StabilityColumn>& stability_columns() {
  static const std::vector<StabilityColumn> c{
      {"t", F, "s", 1, false},
      {"noise_floor", F, "pN/nm", 1, false},
      {"asymmetry", F, "", 1, false},
      {"antisymmetric_norm", F, "pN/nm", 1, false},
      {"max_abs_eigenvalue", F, "pN/nm", 1, false},
      {"mean_ipr_stable", F, "", 1, false},
      {"geometric_mean_stable", F, "pN/nm", 1, false},
      {"lambda_p", F, "pN/nm", 1, false},
      {"dHd", F, "pN/nm", 1, false},
      {"captured_weight", F, "", 1, false},
      {"n_soft_projection", F, "", 1, false},
      {"n_stiff_projection", F, "", 1, false},
      {"soft_stiff_ratio", F, "", 1, false},
      {"ks_poisson", F, "", 1, false},
      {"ks_wigner", F, "", 1, false},
      {"mean_spacing_ratio", F, "", 1, false},
      {"spacing_floor", F, "pN/nm", 7, false},
      {"largest_ks_poisson", F, "", 7, false},
      {"largest_ks_wigner", F, "", 7, false},
      {"largest_mean_spacing_ratio", F, "", 7, false},
      {"study_ks_poisson", F, "", 7, false},
      {"study_ks_wigner", F, "", 7, false},
      {"study_mean_spacing_ratio", F, "", 7, false},
      {"hessian_seconds", F, "s", 1, false},
      {"eigen_seconds", F, "s", 1, false},
      {"max_residual", F, "", 1, false},
      {"dos_lo", F, "pN/nm", 2, false},
      {"dos_hi", F, "pN/nm", 2, false},
      {"spacing_histogram_max", F, "", 2, false},
      {"cycle", I, "", 1, false},
      {"dofs", I, "", 1, false},
      {"components", I, "", 1, false},
      {"n_requested", I, "", 1, false},
      {"n_converged", I, "", 1, false},
      {"n_unstable", I, "", 1, false},
      {"n_soft", I, "", 1, false},
      {"n_stiff", I, "", 1, false},
      {"n_unstable_computed", I, "", 7, false},
      {"n_soft_computed", I, "", 7, false},
      {"n_stiff_computed", I, "", 7, false},
      {"n_levels", I, "", 7, false},
      {"n_spacings", I, "", 1, false},
      {"spacing_components", I, "", 7, false},
      {"largest_n_levels", I, "", 7, false},
      {"largest_n_spacings", I, "", 7, false},
      {"study_n_levels", I, "", 7, false},
      {"study_n_spacings", I, "", 7, false},
      {"has_projection", I, "", 1, false},
      {"eigenvalues", F, "pN/nm", 1, true},
      {"ipr", F, "", 1, true},
      {"residuals", F, "", 1, true},
      {"dos", F, "nm/pN", 2, true},  // modes per unit of eigenvalue
      {"spacing_histogram", F, "", 2, true},
      {"study_spacing_histogram", F, "", 7, true},
  };
  return c;
}

}  // namespace

const std::map<std::string, std::string>& stability_renamed_before_v7() {
  // column of a version <= 6 file <- the version-7 column with its meaning
  static const std::map<std::string, std::string> m{{"n_unstable", "n_unstable_computed"},
                                                    {"n_soft", "n_soft_computed"},
                                                    {"n_stiff", "n_stiff_computed"},
                                                    {"ks_poisson", "study_ks_poisson"},
                                                    {"ks_wigner", "study_ks_wigner"},
                                                    {"mean_spacing_ratio", "study_mean_spacing_ratio"},
                                                    {"n_spacings", "study_n_levels"},
                                                    {"spacing_histogram", "study_spacing_histogram"}};
  return m;
}

TrajectorySchema run_schema(std::int64_t version) {
  if (version < kOldestRunFormatVersion || version > kRunFormatVersion)
    throw std::invalid_argument("run_schema: no run-file version " + std::to_string(version));
  TableSchema cycles{kCyclesTable, {}, {}};
  cycles.scalars = {f64("t", "s"), f64("U", "pN nm"), f64("dU", "pN nm")};
  for (const auto& n : term_names()) cycles.scalars.push_back(f64("U_" + n, "pN nm"));
  cycles.scalars.push_back(f64("max_force", "pN"));
  for (const char* w : {"wall_seconds", "chemistry_seconds", "minimization_seconds", "bookkeeping_seconds"})
    cycles.scalars.push_back(f64(w, "s"));
  if (version >= 7) cycles.scalars.push_back(f64("stability_seconds", "s"));
  if (version >= 8)
    for (const auto& c : {f64("U_before_minimization", "pN nm"), f64("displacement_nm", "nm"),
                          f64("mean_filament_speed_nm_s", "nm/s"), f64("tension_entropy", "nats"), f64("dH", "nats"),
                          f64("mean_node_connectivity", "")})
      cycles.scalars.push_back(c);
  for (std::size_t k = 0; k < sim::kNumReactionKinds; ++k)
    cycles.scalars.push_back(i64("n_" + std::string(sim::to_string(static_cast<sim::ReactionKind>(k)))));
  for (const char* n : {"minimizer_iterations", "minimizer_evaluations", "stop_reason", "beads", "cylinders", "filaments", "linkers", "motors",
                        "free_actin"})
    cycles.scalars.push_back(i64(n));
  if (version >= 8) {
    cycles.scalars.push_back(i64("graph_components"));
    cycles.arrays.push_back(f64("filament_displacement_nm", "nm"));
  }

  TableSchema snaps{kSnapshotsTable, {f64("t", "s"), f64("U", "pN nm"), i64("cycle"), i64("next_bead_id")}, {}};
  snaps.arrays = {f64("box", "nm"),
                  f64("bead_positions", "nm"),
                  f64("linker_positions", ""),
                  f64("linker_rest_length", "nm"),
                  f64("motor_positions", ""),
                  f64("motor_rest_length", "nm"),
                  f64("motor_heads_bound", ""),
                  f64("cylinder_tension", "pN"),
                  f64("linker_tension", "pN"),
                  f64("motor_tension", "pN"),
                  i64("bead_ids"),
                  i64("filament_beads"),
                  i64("cylinder_monomers"),
                  i64("linker_sites"),
                  i64("motor_sites"),
                  i64("motor_heads_total")};

  TableSchema stab{kStabilityTable, {}, {}};
  for (const auto& c : stability_columns()) {
    if (c.since > version) continue;
    (c.array ? stab.arrays : stab.scalars).push_back({c.name, c.type, c.unit});
  }
  return {{cycles, snaps, stab}};
}

Record cycle_to_record(const sim::CycleRecord& r, const analysis::CycleObservables& o, double stability_seconds) {
  Record rec;
  rec.f = {r.t, r.energy, r.energy_change};
  for (const auto& n : term_names()) {
    double u = 0.0;
    for (const auto& te : r.terms)
      if (te.name == n) u = te.energy;
    rec.f.push_back(u);
  }
  rec.f.push_back(r.max_force);
  // The observers' time is bookkeeping but for the stability analysis, which has its own column.
  rec.f.insert(rec.f.end(), {r.wall_seconds, r.chemistry_seconds, r.minimization_seconds,
                             r.bookkeeping_seconds + r.observer_seconds - stability_seconds, stability_seconds});
  rec.f.insert(rec.f.end(), {r.energy_before_minimization, o.displacement_nm, o.mean_filament_speed_nm_s,
                             o.tension_entropy, o.dH, o.mean_node_connectivity});
  rec.i.assign(r.events.begin(), r.events.end());
  rec.i.insert(rec.i.end(), {r.minimizer_iterations, r.minimizer_evaluations, static_cast<std::int64_t>(r.stop_reason), r.beads, r.cylinders,
                             r.filaments, r.linkers, r.motors, r.free_actin, o.graph_components});
  rec.af = {o.filament_displacement_nm};
  return rec;
}

Record snapshot_to_record(const sim::CycleRecord& r, const sim::Network& net, const sim::MechanicsParams& p) {
  Record rec;
  rec.f = {r.t, r.energy};
  rec.i = {r.cycle, static_cast<std::int64_t>(net.next_bead_id)};
  std::vector<double> box(net.box.begin(), net.box.end());
  std::vector<std::int64_t> ids, fil_beads, monomers, lsites, msites, heads;
  for (const auto& f : net.filaments) {
    fil_beads.push_back(static_cast<std::int64_t>(f.beads.size()));
    for (auto id : f.bead_ids) ids.push_back(static_cast<std::int64_t>(id));
    monomers.insert(monomers.end(), f.cylinder_monomers.begin(), f.cylinder_monomers.end());
  }
  std::vector<double> lpos, lrest, mpos, mrest, mbound;
  auto site = [](std::vector<std::int64_t>& s, std::vector<double>& pos, const sim::BindingSite& b) {
    s.push_back(static_cast<std::int64_t>(b.filament));
    s.push_back(static_cast<std::int64_t>(b.cylinder));
    pos.push_back(b.position);
  };
  for (const auto& l : net.linkers) {
    site(lsites, lpos, l.a);
    site(lsites, lpos, l.b);
    lrest.push_back(l.rest_length);
  }
  for (const auto& m : net.motors) {
    site(msites, mpos, m.a);
    site(msites, mpos, m.b);
    mrest.push_back(m.rest_length);
    mbound.push_back(m.heads_bound);
    heads.push_back(m.heads_total);
  }
  const sim::ElementTensions t = sim::element_tensions(net, p);
  rec.af = {box, net.positions(), lpos, lrest, mpos, mrest, mbound, t.cylinders, t.linkers, t.motors};
  rec.ai = {ids, fil_beads, monomers, lsites, msites, heads};
  return rec;
}

std::int64_t snapshot_cycle(const TrajectoryReader& r, std::int64_t i) {
  const auto n = r.rows(kSnapshotsTable);
  if (i < 0 || i >= n)
    throw FormatError(r.path() + ": snapshot " + std::to_string(i) + " is out of range [0, " + std::to_string(n) + ")");
  return r.int_value(kSnapshotsTable, "cycle", i);
}

sim::Network read_snapshot(const TrajectoryReader& r, std::int64_t i) {
  return read_snapshot(r, i, read_run_config(r).mechanics);
}

sim::Network read_snapshot(const TrajectoryReader& r, std::int64_t i, const sim::MechanicsParams& mechanics) {
  const auto n = r.rows(kSnapshotsTable);
  const std::string where = r.path() + ": snapshot " + std::to_string(i);
  if (i < 0 || i >= n) throw FormatError(where + " is out of range [0, " + std::to_string(n) + ")");
  auto fa = [&](const char* name) { return r.array(kSnapshotsTable, name, i); };
  auto ia = [&](const char* name) { return r.int_array(kSnapshotsTable, name, i); };
  sim::Network net;
  const auto box = fa("box");
  if (box.size() != 3) throw FormatError(where + ": box has " + std::to_string(box.size()) + " values, expected 3");
  net.box = {box[0], box[1], box[2]};
  const auto pos = fa("bead_positions");
  const auto ids = ia("bead_ids");
  const auto fil_beads = ia("filament_beads");
  const auto monomers = ia("cylinder_monomers");
  std::size_t b = 0, c = 0;
  for (const auto nb : fil_beads) {
    if (nb < 2) throw FormatError(where + ": a filament with " + std::to_string(nb) + " beads (at least 2)");
    sim::Filament f;
    for (std::int64_t k = 0; k < nb; ++k, ++b) {
      if (3 * b + 2 >= pos.size() || b >= ids.size()) throw FormatError(where + ": bead arrays are too short");
      f.beads.push_back({pos[3 * b], pos[3 * b + 1], pos[3 * b + 2]});
      f.bead_ids.push_back(static_cast<std::uint64_t>(ids[b]));
    }
    for (std::int64_t k = 0; k + 1 < nb; ++k, ++c) {
      if (c >= monomers.size()) throw FormatError(where + ": cylinder_monomers is too short");
      f.cylinder_monomers.push_back(monomers[c]);
    }
    net.filaments.push_back(std::move(f));
  }
  if (3 * b != pos.size() || b != ids.size() || c != monomers.size())
    throw FormatError(where + ": bead or cylinder arrays do not match filament_beads");
  auto sites = [&](const std::vector<std::int64_t>& s, const std::vector<double>& p, std::size_t k) {
    return sim::BindingSite{static_cast<std::size_t>(s[2 * k]), static_cast<std::size_t>(s[2 * k + 1]), p[k]};
  };
  const auto ls = ia("linker_sites");
  const auto lp = fa("linker_positions");
  const auto lr = fa("linker_rest_length");
  if (ls.size() != 4 * lr.size() || lp.size() != 2 * lr.size()) throw FormatError(where + ": linker arrays disagree");
  for (std::size_t k = 0; k < lr.size(); ++k) net.linkers.push_back({sites(ls, lp, 2 * k), sites(ls, lp, 2 * k + 1), lr[k]});
  const auto ms = ia("motor_sites");
  const auto mp = fa("motor_positions");
  const auto mr = fa("motor_rest_length");
  const auto mb = fa("motor_heads_bound");
  const auto mh = ia("motor_heads_total");
  if (ms.size() != 4 * mr.size() || mp.size() != 2 * mr.size() || mb.size() != mr.size() || mh.size() != mr.size())
    throw FormatError(where + ": motor arrays disagree");
  for (std::size_t k = 0; k < mr.size(); ++k)
    net.motors.push_back({sites(ms, mp, 2 * k), sites(ms, mp, 2 * k + 1), mr[k], mh[k], mb[k]});
  net.next_bead_id = static_cast<std::uint64_t>(r.int_value(kSnapshotsTable, "next_bead_id", i));
  try {
    net.validate(mechanics);
  } catch (const std::exception& e) {
    throw FormatError(where + ": " + e.what());
  }
  return net;
}

namespace {

// The version of a file written before run_format_version existed, from what changed:
// 2 added the density of states to /stability, 3 minimizer.preconditioner_refresh, 4
// minimizer.far_pair_distance, 5 minimizer.preconditioner_cross_links.
std::int64_t legacy_run_format_version(const TrajectoryReader& r, const std::string& config_text) {
  toml::table parsed;
  try {
    parsed = toml::parse(config_text);
  } catch (const toml::parse_error& e) {
    throw FormatError(r.path() + ": attribute config_toml is not valid TOML: " + std::string(e.description()));
  }
  if (parsed["minimizer"]["preconditioner_cross_links"]) return 5;
  if (parsed["minimizer"]["far_pair_distance"]) return 4;
  if (parsed["minimizer"]["preconditioner_refresh"]) return 3;
  return r.has_column(kStabilityTable, "dos") ? 2 : 1;
}

}  // namespace

std::int64_t run_format_version(const TrajectoryReader& r) {
  if (!r.has_attribute("config_toml")) throw FormatError(r.path() + ": missing root attribute 'config_toml'");
  if (!r.has_attribute("run_format_version")) return legacy_run_format_version(r, r.attribute("config_toml"));
  const auto v = r.int_attribute("run_format_version");
  if (!v) throw FormatError(r.path() + ": root attribute 'run_format_version' is not an integer");
  if (*v > kRunFormatVersion)
    throw FormatError(r.path() + ": run-file format version " + std::to_string(*v) +
                      " is newer than this cytoquake reads (versions " + std::to_string(kOldestRunFormatVersion) +
                      " to " + std::to_string(kRunFormatVersion) + "); use a newer cytoquake");
  if (*v < kOldestRunFormatVersion)
    throw FormatError(r.path() + ": run-file format version " + std::to_string(*v) + " does not exist (valid: " +
                      std::to_string(kOldestRunFormatVersion) + " to " + std::to_string(kRunFormatVersion) + ")");
  return *v;
}

Config read_run_config(const TrajectoryReader& r) {
  const std::int64_t version = run_format_version(r);
  const std::string text = r.attribute("config_toml");
  ConfigOptions options;
  options.integer_booleans = version <= 5;
  Config c = parse_config(text, r.path() + " (attribute config_toml)", options);
  // Keys a version's files lack: the minimiser its runs started with, so that a resumed run
  // goes on with the same method.
  if (version <= 2) c.minimizer.preconditioner_refresh = 0;
  if (version <= 3) c.minimizer.far_pair_distance = 0.0;
  if (version <= 4) c.minimizer.preconditioner_cross_links = true;
  return c;
}

RunWriter::RunWriter(TrajectoryWriter w, std::int64_t version)
    : writer_(std::move(w)), version_(version), current_(run_schema()), stored_(run_schema(version)) {}

RunWriter RunWriter::create(const std::string& path, Attributes attributes, bool overwrite) {
  attributes["run_format_version"] = kRunFormatVersion;
  return RunWriter(TrajectoryWriter(path, run_schema(), std::move(attributes), overwrite), kRunFormatVersion);
}

RunWriter RunWriter::resume(const std::string& path) {
  std::int64_t version = 0;
  bool explicit_version = false;
  {
    const TrajectoryReader r(path);
    version = run_format_version(r);
    explicit_version = r.has_attribute("run_format_version");
  }
  RunWriter w(TrajectoryWriter::reopen(path, run_schema(version)), version);
  // From now on the file says which version it is (it keeps the one it was written in).
  if (!explicit_version) w.writer_.set_attribute("run_format_version", version);
  return w;
}

void RunWriter::append(const std::string& table, const Record& record) {
  const std::size_t t = current_.index(table);
  if (version_ == kRunFormatVersion) {
    writer_.append(t, record);
    return;
  }
  // An older file keeps its columns' meanings: before version 7, /stability's counts were of
  // the computed pairs and its spacing statistics the study's, and the stability analysis was
  // booked under bookkeeping_seconds.
  std::map<std::string, std::string> source;
  Record adapted = record;
  if (version_ <= 6 && table == kStabilityTable) source = stability_renamed_before_v7();
  if (version_ <= 6 && table == kCyclesTable) {
    const TableSchema& c = current_.tables[t];
    std::size_t book = 0, stab = 0, k = 0;
    for (const auto& col : c.scalars) {
      if (col.type != ColumnType::Float64) continue;
      if (col.name == "bookkeeping_seconds") book = k;
      if (col.name == "stability_seconds") stab = k;
      ++k;
    }
    adapted.f.at(book) += adapted.f.at(stab);
  }
  writer_.append(stored_.index(table), project_record(current_.tables[t], stored_.table(table), adapted, source));
}

// ---------------------------------------------------------------------------------------

std::string format_checkpoint(const sim::SimulationState& s, const sim::MechanicsParams& p) {
  (void)p;
  json j;
  j["version"] = kCheckpointVersion;
  j["network"] = json::parse(format_network({s.network, json::object()}));
  j["copies"] = s.chemistry.copies;
  j["linker_tension"] = s.chemistry.linker_tension;
  j["motor_tension"] = s.chemistry.motor_tension;
  j["end_load"] = s.chemistry.end_load;
  j["linker_slot"] = s.chemistry.linker_slot;
  j["motor_slot"] = s.chemistry.motor_slot;
  json budget = json::array(), tref = json::array(), prop = json::array();
  for (const auto& r : s.reactions) {
    budget.push_back(r.budget);
    tref.push_back(r.reference_time);
    prop.push_back(r.propensity);
  }
  j["nrm_budget"] = budget;
  j["nrm_reference_time"] = tref;
  j["nrm_propensity"] = prop;
  j["time"] = s.time;
  j["cycle"] = s.cycle;
  j["energy"] = s.energy;
  j["rng"] = s.rng;
  j["configuration_heads_bound"] = s.configuration_heads_bound;
  return j.dump();
}

sim::SimulationState parse_checkpoint(const std::string& text, const sim::MechanicsParams& p,
                                      const std::string& source) {
  try {
    const json j = parse_json(text, source + " (checkpoint)");
    const auto version = j.at("version").get<std::int64_t>();
    if (version < 1 || version > kCheckpointVersion)
      throw FormatError(source + ": checkpoint version " + j.at("version").dump() + " is not supported (valid: 1 to " +
                        std::to_string(kCheckpointVersion) + ")");
    sim::SimulationState s;
    s.reaction_layout = version == 1 ? 1 : sim::Mechanochemistry::kReactionLayout;
    s.network = parse_network(j.at("network").dump(), p, source + " (checkpoint network)").network;
    s.chemistry.copies = j.at("copies").get<std::vector<std::vector<std::int64_t>>>();
    s.chemistry.linker_tension = j.at("linker_tension").get<std::vector<double>>();
    s.chemistry.motor_tension = j.at("motor_tension").get<std::vector<double>>();
    s.chemistry.end_load = j.at("end_load").get<std::vector<double>>();
    s.chemistry.linker_slot = j.at("linker_slot").get<std::vector<std::int64_t>>();
    s.chemistry.motor_slot = j.at("motor_slot").get<std::vector<std::int64_t>>();
    const auto budget = j.at("nrm_budget").get<std::vector<double>>();
    const auto tref = j.at("nrm_reference_time").get<std::vector<double>>();
    const auto prop = j.at("nrm_propensity").get<std::vector<double>>();
    if (budget.size() != tref.size() || budget.size() != prop.size())
      throw FormatError(source + ": checkpoint reaction arrays disagree");
    for (std::size_t r = 0; r < budget.size(); ++r) s.reactions.push_back({budget[r], tref[r], prop[r]});
    s.time = j.at("time").get<double>();
    s.cycle = j.at("cycle").get<std::int64_t>();
    s.energy = j.at("energy").get<double>();
    s.rng = j.at("rng").get<std::string>();
    s.configuration_heads_bound = j.at("configuration_heads_bound").get<std::vector<double>>();
    return s;
  } catch (const json::exception& e) {
    throw FormatError(source + ": malformed checkpoint: " + e.what());
  }
}

std::vector<std::int64_t> parse_snapshot_spec(const std::string& spec, std::int64_t n, const std::string& source) {
  auto bad = [&](const std::string& why) {
    return FormatError(source + ": --snapshot " + spec + ": " + why + " (valid: I, A:B half-open, or all, with " +
                       std::to_string(-n) + " <= I < " + std::to_string(n) + "; negative counts from the end)");
  };
  if (n <= 0) throw FormatError(source + ": has no snapshots");
  auto number = [&](const std::string& s) {
    std::size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(s, &used);
    } catch (...) {
      throw bad("'" + s + "' is not an index");
    }
    if (used != s.size()) throw bad("'" + s + "' is not an index");
    return static_cast<std::int64_t>(v);
  };
  std::vector<std::int64_t> out;
  if (spec == "all") {
    for (std::int64_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  // A negative index counts from the end (-1 is the last snapshot).
  auto from_end = [n](std::int64_t i) { return i < 0 ? i + n : i; };
  const auto colon = spec.find(':');
  if (colon == std::string::npos) {
    const auto i = from_end(number(spec));
    if (i < 0 || i >= n) throw bad("index out of range");
    return {i};
  }
  const auto a = from_end(number(spec.substr(0, colon))), b = from_end(number(spec.substr(colon + 1)));
  if (a < 0 || b > n || a >= b) throw bad("range out of bounds or empty");
  for (std::int64_t i = a; i < b; ++i) out.push_back(i);
  return out;
}

}  // namespace cytoquake::io

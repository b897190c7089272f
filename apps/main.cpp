// cytoquake command line: argument parsing and output formatting only; the work is done by
// the sim, io and stability libraries.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>

#include "apps/commands.hpp"
#include "cytoquake/version.hpp"
#include "io/config_toml.hpp"
#include "io/format_error.hpp"
#include "io/matrix_market.hpp"
#include "io/network_json.hpp"
#include "io/run_file.hpp"
#include "io/trajectory.hpp"
#include "io/vtk.hpp"
#include "apps/allocator.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/minimize/energy_minimizer.hpp"
#include "sim/core/network_builder.hpp"
#include "stability/crosscheck.hpp"
#include "stability/hessian.hpp"
#include "stability/measures.hpp"
#include "stability/modes.hpp"
#include "stability/slepc_session.hpp"
#include "stability/spacings.hpp"

namespace {

using namespace cytoquake;
using nlohmann::json;

using app::kExitFailure;
using app::kExitNotConverged;

io::Config load_config(const std::string& path) { return path.empty() ? io::Config{} : io::read_config(path); }

// Checked before any work: an existing output needs --force, and its directory must exist.
void refuse_overwrite(const std::string& path, bool force) {
  if (!force && std::filesystem::exists(path))
    throw std::runtime_error(path + ": output file exists (use --force to overwrite)");
  const auto dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw std::runtime_error(path + ": directory " + dir.string() + " does not exist");
}

std::string fixed(double v, int prec = 6) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}

struct EnergyReport {
  double total = 0.0;
  std::vector<sim::TermEnergy> terms;
  double max_force = 0.0;
};

EnergyReport evaluate(sim::ForceField& ff, std::span<const double> x) {
  EnergyReport r;
  r.terms = ff.energy_by_term(x);
  std::vector<double> f(x.size());
  r.total = ff.energy_and_forces(x, f);
  r.max_force = sim::max_bead_norm(f);
  return r;
}

json terms_json(const EnergyReport& r) {
  json t = json::object();
  for (const auto& e : r.terms) t[e.name] = e.energy;
  return t;
}

void print_energy_table(const EnergyReport& r, double kT, std::ostream& os) {
  os << "  total            " << fixed(r.total) << " pN nm  (" << fixed(r.total / kT, 3) << " kT)\n";
  for (const auto& e : r.terms) {
    std::string name = e.name;
    name.resize(16, ' ');
    os << "    " << name << " " << fixed(e.energy) << " pN nm\n";
  }
  os << "  max bead force   " << fixed(r.max_force) << " pN\n";
}

int cmd_energy(const std::string& net_path, const std::string& cfg_path, bool as_json) {
  const io::Config cfg = load_config(cfg_path);
  const io::NetworkDocument doc = io::read_network(net_path, cfg.mechanics);
  sim::ForceField ff(doc.network, cfg.mechanics);
  const auto x = doc.network.positions();
  const EnergyReport r = evaluate(ff, x);
  if (as_json) {
    std::cout << json{{"total_pN_nm", r.total}, {"terms", terms_json(r)}, {"max_force_pN", r.max_force}}.dump() << "\n";
  } else {
    const auto& n = doc.network;
    std::cout << net_path << ": " << n.filaments.size() << " filaments, " << n.num_beads() << " beads, "
              << n.linkers.size() << " linkers, " << n.motors.size() << " motors\n";
    print_energy_table(r, cfg.mechanics.kT, std::cout);
  }
  return 0;
}

int cmd_minimize(const std::string& net_path, const std::string& out, const std::string& cfg_path, double ftol,
                 std::int64_t max_iter, bool force, bool as_json) {
  io::Config cfg = load_config(cfg_path);
  if (ftol > 0.0) cfg.minimizer.force_tolerance = ftol;
  if (max_iter > 0) cfg.minimizer.max_iterations = max_iter;
  cfg.minimizer.validate();
  refuse_overwrite(out, force);
  io::NetworkDocument doc = io::read_network(net_path, cfg.mechanics);
  sim::ForceField ff(doc.network, cfg.mechanics);
  auto x = doc.network.positions();
  const EnergyReport before = evaluate(ff, x);
  const sim::MinimizeResult res = sim::minimize(ff, x, cfg.minimizer);
  const EnergyReport after = evaluate(ff, x);
  doc.network.set_positions(x);
  doc.meta["minimize"] = {{"stop_reason", std::string(sim::to_string(res.reason))},
                          {"iterations", res.iterations},
                          {"force_tolerance_pN", cfg.minimizer.force_tolerance},
                          {"max_force_pN", after.max_force},
                          {"cytoquake_version", kVersion}};
  io::write_network(out, doc);
  if (as_json) {
    std::cout << json{{"stop_reason", std::string(sim::to_string(res.reason))},
                      {"iterations", res.iterations},
                      {"evaluations", res.evaluations},
                      {"energy_before_pN_nm", before.total},
                      {"energy_after_pN_nm", after.total},
                      {"terms_before", terms_json(before)},
                      {"terms_after", terms_json(after)},
                      {"max_force_pN", after.max_force}}
                     .dump()
              << "\n";
  } else {
    std::cout << net_path << ": " << doc.network.num_beads() << " beads\n";
    std::cout << "before minimisation:\n";
    print_energy_table(before, cfg.mechanics.kT, std::cout);
    std::cout << "after minimisation (" << sim::to_string(res.reason) << ", " << res.iterations << " iterations, "
              << res.evaluations << " evaluations, F_T = " << cfg.minimizer.force_tolerance << " pN):\n";
    print_energy_table(after, cfg.mechanics.kT, std::cout);
    std::cout << "wrote " << out << "\n";
  }
  return res.reason == sim::StopReason::ForceTolerance ? 0 : kExitNotConverged;
}

int cmd_generate(const sim::RandomNetworkSpec& spec, std::uint64_t seed, const std::string& out,
                 const std::string& cfg_path, bool force) {
  const io::Config cfg = load_config(cfg_path);
  refuse_overwrite(out, force);
  std::mt19937_64 rng(seed);
  io::NetworkDocument doc;
  doc.network = sim::random_network(spec, cfg.mechanics, rng);
  doc.meta["generator"] = {{"command", "cytoquake generate"},
                           {"seed", seed},
                           {"filaments", spec.filaments},
                           {"cylinders_per_filament", spec.cylinders_per_filament},
                           {"linkers", spec.linkers},
                           {"motors", spec.motors},
                           {"hinge_angle_sd_rad", spec.hinge_angle_sd},
                           {"cytoquake_version", kVersion}};
  io::write_network(out, doc);
  std::cout << "wrote " << out << ": " << doc.network.filaments.size() << " filaments, " << doc.network.num_beads()
            << " beads, " << doc.network.linkers.size() << " linkers, " << doc.network.motors.size() << " motors\n";
  return 0;
}

struct ModesOptions {
  std::string input, cfg_path, export_hessian, out, snapshot, hessian = "colored";
  double step = stability::kDefaultHessianStep;
  double lambda_t = stability::kDefaultStiffThreshold;
  stability::SpacingSelection spacing;
  std::size_t dos_bins = stability::kDosBins;
  stability::SpectrumChoice spectrum;
  bool as_json = false, force = false;
};

io::CoordinateMatrix lower_triangle(const stability::BlockHessian& h) {
  io::CoordinateMatrix m;
  m.rows = m.cols = static_cast<std::int64_t>(h.dofs());
  m.symmetric = true;
  for (std::size_t i = 0; i < h.num_beads; ++i)
    for (std::size_t k = h.row_start[i]; k < h.row_start[i + 1]; ++k)
      for (int mu = 0; mu < 3; ++mu)
        for (int nu = 0; nu < 3; ++nu) {
          const auto r = static_cast<std::int64_t>(3 * i + mu), c = static_cast<std::int64_t>(3 * h.col[k] + nu);
          const double v = h.blocks[9 * k + 3 * mu + nu];
          if (c > r || v == 0.0) continue;
          m.row.push_back(r);
          m.col.push_back(c);
          m.value.push_back(v);
        }
  return m;
}

stability::HessianMethod o_method(const ModesOptions& o) { return stability::hessian_method_from_string(o.hessian); }

json analysis_json(const stability::ConfigurationAnalysis& a, const ModesOptions& o,
                   const stability::MotionProjection* p) {
  const auto& m = a.modes;
  const auto& sp = a.spacing;
  json j{{"dofs", a.hessian.dofs()},
         {"eigenvalues", m.eigenvalues},
         {"ipr", m.ipr},
         {"residuals", m.residuals},
         {"spectrum", a.request.describe()},
         {"solver", m.solver},
         {"requested", m.requested},
         {"converged", m.converged},
         {"n_unstable", a.counts.unstable},
         {"n_soft", a.counts.soft},
         {"n_stiff", a.counts.stiff},
         {"mean_ipr_stable", a.counts.mean_ipr_stable},
         {"geometric_mean_stable_pN_per_nm", a.counts.geometric_mean_stable},
         {"noise_floor", a.noise_floor},
         {"dos", {{"lo_pN_per_nm", a.dos_lo}, {"hi_pN_per_nm", a.dos_hi}, {"density", a.dos}}},
         {"level_spacing",
          {{"levels", sp.levels},
           {"lambda_min", a.spacing_selection.lambda_min},
           {"lambda_max", a.spacing_selection.lambda_max},
           {"ipr_min", a.spacing_selection.ipr_min},
           {"ks_poisson", sp.ks_poisson},
           {"ks_wigner", sp.ks_wigner},
           {"mean_ratio", sp.mean_ratio},
           {"histogram", sp.histogram},
           {"histogram_max", sp.histogram_max}}},
         {"lambda_T", o.lambda_t},
         {"asymmetry", a.hessian.asymmetry},
         {"components", m.num_components},
         {"hessian_method", std::string(stability::to_string(o_method(o)))},
         {"hessian_step_nm", o.step},
         {"hessian_colors", a.hessian.colors},
         {"hessian_seconds", a.hessian.seconds},
         {"eigen_seconds", m.seconds}};
  if (p)
    j["projection"] = json{{"lambda_p", p->lambda_p},
                           {"dHd", p->dHd},
                           {"captured_weight", p->captured_weight},
                           {"n_soft", p->n_soft},
                           {"n_stiff", p->n_stiff},
                           {"soft_stiff_ratio", p->soft_stiff_ratio}};
  return j;
}

void print_analysis(std::ostream& os, const std::string& label, const stability::ConfigurationAnalysis& a,
                    const ModesOptions& o, const stability::MotionProjection* p) {
  const auto& m = a.modes;
  const auto& c = a.counts;
  const auto& sp = a.spacing;
  const auto& h = a.hessian;
  os << label << ": " << h.dofs() << " dofs, " << m.num_components << " connected components\n"
     << "  Hessian (" << stability::to_string(o_method(o)) << ", h = " << o.step << " nm): " << h.nonzeros()
     << " nonzeros, asymmetry " << h.asymmetry << ", " << fixed(h.seconds, 3) << " s\n"
     << "  spectrum (" << a.request.describe() << ", " << m.solver << "): " << m.converged << " of " << m.requested
     << " eigenpairs converged, worst residual " << a.max_residual << ", " << fixed(m.seconds, 3) << " s\n"
     << "  noise floor tau = " << a.noise_floor << " pN/nm, lambda_T = " << o.lambda_t << " pN/nm\n"
     << "  unstable " << c.unstable << ", soft " << c.soft << ", stiff " << c.stiff << "\n"
     << "  mean IPR of stable modes " << fixed(c.mean_ipr_stable, 3) << ", geometric mean of stable eigenvalues "
     << c.geometric_mean_stable << " pN/nm\n"
     << "  level spacings of " << sp.levels << " soft delocalised modes: mean ratio " << sp.mean_ratio << " (Poisson "
     << stability::kPoissonMeanRatio << ", GOE " << stability::kGoeMeanRatio << "), KS distance to Poisson "
     << sp.ks_poisson << ", to Wigner-Dyson " << sp.ks_wigner << "\n";
  if (!m.eigenvalues.empty())
    os << "  lowest eigenvalue " << m.eigenvalues.front() << ", highest " << m.eigenvalues.back() << " pN/nm\n";
  if (p)
    os << "  motion to the next cycle: lambda_P = " << p->lambda_p << " pN/nm, d^T H d = " << p->dHd
       << ", captured weight " << p->captured_weight << ", n_soft/n_stiff = " << p->soft_stiff_ratio << "\n";
}

// Records travel between processes as JSON; NaN (no projection) as null.
json record_json(const io::Record& r) {
  json f = json::array();
  for (double v : r.f) f.push_back(std::isnan(v) ? json(nullptr) : json(v));
  return {{"f", f}, {"i", r.i}, {"af", r.af}, {"ai", r.ai}};
}
io::Record record_from_json(const json& j) {
  io::Record r;
  for (const auto& v : j["f"]) r.f.push_back(v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>());
  r.i = j["i"].get<std::vector<std::int64_t>>();
  r.af = j["af"].get<std::vector<std::vector<double>>>();
  r.ai = j["ai"].get<std::vector<std::vector<std::int64_t>>>();
  return r;
}

int cmd_modes(const ModesOptions& o, const std::vector<std::string>& petsc_args) {
  stability::AnalysisOptions ao;
  ao.hessian = {stability::hessian_method_from_string(o.hessian), o.step};
  ao.spectrum = o.spectrum;
  ao.lambda_t = o.lambda_t;
  ao.spacing = o.spacing;
  ao.dos_bins = o.dos_bins;
  ao.spectrum.check();
  if (!o.export_hessian.empty()) refuse_overwrite(o.export_hessian, o.force);
  if (!o.out.empty()) refuse_overwrite(o.out, o.force);
  const auto inputs = app::load_inputs(o.input, o.cfg_path, o.snapshot);
  if (!o.export_hessian.empty() && inputs.size() != 1)
    throw std::runtime_error("--export-hessian needs exactly one configuration (--snapshot I)");
  for (const auto& in : inputs)
    if (in.network.num_beads() == 0) throw std::runtime_error(in.label + ": the network has no beads");
  // Consecutive cycles in the selection: the motion between them is projected on the modes.
  auto successor = [&](std::size_t k) {
    return k + 1 < inputs.size() && inputs[k].cycle >= 0 && inputs[k + 1].cycle == inputs[k].cycle + 1;
  };
  for (std::size_t k = 0; k < inputs.size(); ++k) ao.keep_vectors = ao.keep_vectors || successor(k);
  stability::SlepcSession session(petsc_args);
  // Under mpirun every process computes; only the first one writes files and prints.
  const bool primary = session.rank() == 0;
  if (!primary) std::cout.setstate(std::ios::failbit);
  std::optional<io::TrajectoryWriter> writer;
  const io::TrajectorySchema schema{{io::run_schema().table(io::kStabilityTable)}};
  if (!o.out.empty() && primary)
    writer.emplace(o.out, schema,
                   std::map<std::string, std::string>{{"source", o.input},
                                                      {"program_version", std::string("cytoquake ") + kVersion}},
                   o.force);
  // Several snapshots under mpirun: each process analyses every P-th one on its own (local
  // solves), and process 0 collects, prints and writes them in order. One configuration:
  // every process works on it together (distributed matrix and solvers).
  const int nproc = session.size();
  const bool spread = nproc > 1 && inputs.size() > 1;
  ao.local = spread;
  std::vector<std::string> mine;  // per analysed input: JSON {k, converged, record, text}
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (spread && static_cast<int>(k % static_cast<std::size_t>(nproc)) != session.rank()) continue;
    const auto& in = inputs[k];
    sim::ForceField ff(in.network, in.mechanics);
    const auto x = in.network.positions();
    const stability::ConfigurationAnalysis a = stability::analyse_configuration(ff, x, ao);
    if (!o.export_hessian.empty() && primary)
      io::write_matrix_market(o.export_hessian, lower_triangle(a.hessian),
                              "cytoquake symmetrised Hessian (pN/nm) of " + in.label + ", dofs x0 y0 z0 x1 ...");
    stability::MotionProjection proj;
    bool has_proj = false;
    if (successor(k)) {
      const auto& next = inputs[k + 1].network;
      has_proj = stability::project_to_next(a, in.network.bead_id_list(), x, next.bead_id_list(), next.positions(), ao,
                                             proj);
    }
    const stability::MotionProjection* p = has_proj ? &proj : nullptr;
    std::ostringstream text;
    if (o.as_json) text << analysis_json(a, o, p).dump() << "\n";
    else print_analysis(text, in.label, a, o, p);
    mine.push_back(json{{"k", k},
                        {"converged", a.modes.converged == a.modes.requested},
                        {"record", record_json(app::stability_record(a, in.cycle, in.t, p))},
                        {"text", text.str()}}
                       .dump());
  }
  std::vector<std::string> results = spread ? session.gather(mine) : mine;
  bool all_converged = true;
  std::vector<json> ordered;
  for (const auto& r : results) ordered.push_back(json::parse(r));
  std::sort(ordered.begin(), ordered.end(), [](const json& a, const json& b) { return a["k"] < b["k"]; });
  for (const auto& r : ordered) {
    std::cout << r["text"].get<std::string>();
    if (writer) writer->append(0, record_from_json(r["record"]));
    all_converged = all_converged && r["converged"].get<bool>();
  }
  if (writer) {
    writer->flush();
    std::cout.clear();
    if (!o.as_json && primary) std::cout << "wrote " << o.out << " (" << inputs.size() << " configurations)\n";
  }
  return all_converged ? 0 : kExitNotConverged;
}

int cmd_crosscheck(const std::string& input, const std::string& cfg_path, const std::string& snapshot, std::int64_t nev,
                   const std::string& list, bool as_json, const std::vector<std::string>& petsc_args) {
  std::vector<std::string> solvers;
  for (std::size_t start = 0; start <= list.size();) {
    const auto comma = std::min(list.find(',', start), list.size());
    if (comma > start) solvers.push_back(list.substr(start, comma - start));
    start = comma + 1;
  }
  if (solvers.size() < 2) throw std::runtime_error("--solvers '" + list + "': give at least two solvers");
  const auto inputs = app::load_inputs(input, cfg_path, snapshot);
  if (inputs.size() != 1) throw std::runtime_error("crosscheck compares solvers on one configuration (--snapshot I)");
  const auto& in = inputs.front();
  if (in.network.num_beads() == 0) throw std::runtime_error(in.label + ": the network has no beads");
  stability::SlepcSession session(petsc_args);
  const bool primary = session.rank() == 0;
  if (!primary) std::cout.setstate(std::ios::failbit);
  sim::ForceField ff(in.network, in.mechanics);
  const stability::BlockHessian h = stability::assemble_hessian(ff, in.network.positions());
  const stability::Crosscheck cc = stability::crosscheck(h, nev, solvers);
  bool all_ok = true;
  for (const auto& r : cc.runs) all_ok = all_ok && r.error.empty() && r.converged == r.requested;
  if (!primary) return all_ok ? 0 : kExitNotConverged;
  if (as_json) {
    json runs = json::array(), pairs = json::array();
    for (const auto& r : cc.runs)
      runs.push_back({{"name", r.name},
                      {"solver", r.solver},
                      {"requested", r.requested},
                      {"converged", r.converged},
                      {"worst_residual", r.worst_residual},
                      {"seconds", r.seconds},
                      {"eigenvalues", r.eigenvalues},
                      {"error", r.error}});
    for (const auto& p : cc.pairs)
      pairs.push_back({{"a", cc.runs[p.a].name},
                       {"b", cc.runs[p.b].name},
                       {"compared", p.compared},
                       {"max_abs_diff_pN_per_nm", p.max_abs_diff},
                       {"max_rel_diff", p.max_rel_diff}});
    std::cout << json{{"dofs", h.dofs()}, {"nev", nev}, {"runs", runs}, {"pairs", pairs}}.dump() << "\n";
  } else {
    std::cout << in.label << ": " << h.dofs() << " dofs, the " << nev << " smallest eigenpairs\n";
    std::printf("  %-12s %-34s %9s %12s %10s\n", "solver", "ran", "converged", "worst resid", "time (s)");
    for (const auto& r : cc.runs) {
      if (!r.error.empty()) {
        std::printf("  %-12s failed: %s\n", r.name.c_str(), r.error.c_str());
        continue;
      }
      std::printf("  %-12s %-34s %4lld/%-4lld %12.3e %10.3f\n", r.name.c_str(), r.solver.c_str(),
                  static_cast<long long>(r.converged), static_cast<long long>(r.requested), r.worst_residual,
                  r.seconds);
    }
    std::printf("  %-12s %-12s %8s %16s %14s\n", "solver a", "solver b", "compared", "max |dlambda|", "relative");
    for (const auto& p : cc.pairs)
      std::printf("  %-12s %-12s %8zu %16.3e %14.3e\n", cc.runs[p.a].name.c_str(), cc.runs[p.b].name.c_str(),
                  p.compared, p.max_abs_diff, p.max_rel_diff);
  }
  return all_ok ? 0 : kExitNotConverged;
}

struct ExportOptions {
  std::string input, out, format = "vtk", cfg_path, snapshot;
  std::int64_t mode = -1;    // mode index in ascending order of eigenvalue, or -1
  std::int64_t animate = 0;  // frames of the oscillation along the mode
  double amplitude = 10.0;   // nm, largest bead displacement of the animation
  bool force = false;
};

// "out.vtk" -> "out_0007.vtk"
std::string numbered(const std::string& path, std::int64_t i) {
  const std::filesystem::path p(path);
  char idx[32];
  std::snprintf(idx, sizeof idx, "_%04lld", static_cast<long long>(i));
  return (p.parent_path() / (p.stem().string() + idx + p.extension().string())).string();
}

int cmd_export(const ExportOptions& o, const std::vector<std::string>& petsc_args) {
  if (o.format != "vtk" && o.format != "json") throw std::runtime_error("--format must be vtk or json");
  if (o.format == "json" && (o.mode >= 0 || o.animate > 0))
    throw std::runtime_error("--mode and --animate need --format vtk");
  if (o.animate > 0 && o.mode < 0) throw std::runtime_error("--animate needs --mode K");
  const auto inputs = app::load_inputs(o.input, o.cfg_path, o.snapshot);
  if (inputs.size() > 1 && o.format != "vtk")
    throw std::runtime_error("--snapshot A:B writes a numbered VTK series; use --format vtk (or one snapshot)");
  if (inputs.size() > 1 && o.mode >= 0) throw std::runtime_error("--mode needs one configuration (--snapshot I)");
  std::vector<std::string> outputs;
  const std::int64_t frames = o.animate > 0 ? o.animate : static_cast<std::int64_t>(inputs.size());
  if (frames > 1)
    for (std::int64_t i = 0; i < frames; ++i) outputs.push_back(numbered(o.out, i));
  else
    outputs.push_back(o.out);
  for (const auto& p : outputs) refuse_overwrite(p, o.force);
  if (o.format == "json") {
    io::write_network(o.out, {inputs.front().network, json{{"source", inputs.front().label}}});
    std::cout << "wrote " << o.out << "\n";
    return 0;
  }
  io::VtkOptions vo;
  if (inputs.size() > 1) {
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      vo.title = "cytoquake " + inputs[i].label;
      io::write_vtk(outputs[i], inputs[i].network, inputs[i].mechanics, vo);
    }
    std::cout << "wrote " << outputs.size() << " frames " << outputs.front() << " ... " << outputs.back() << "\n";
    return 0;
  }
  const auto& in = inputs.front();
  vo.title = "cytoquake " + in.label;
  const std::size_t dofs = 3 * in.network.num_beads();
  if (o.mode >= 0) {
    if (static_cast<std::size_t>(o.mode) >= dofs)
      throw std::runtime_error("--mode " + std::to_string(o.mode) + " is out of range [0, " + std::to_string(dofs) +
                               ")");
    stability::SlepcSession session(petsc_args);
    sim::ForceField ff(in.network, in.mechanics);
    const auto h = stability::assemble_hessian(ff, in.network.positions());
    auto req = stability::SpectrumRequest::smallest(o.mode + 1);
    req.vectors = true;
    const auto m = stability::solve_modes(h, req);
    if (m.converged < o.mode + 1) throw std::runtime_error("mode " + std::to_string(o.mode) + " did not converge");
    vo.bead_vectors.assign(m.vectors.begin() + static_cast<std::ptrdiff_t>(o.mode * dofs),
                           m.vectors.begin() + static_cast<std::ptrdiff_t>((o.mode + 1) * dofs));
    vo.vector_name = "mode_" + std::to_string(o.mode);
    std::cout << "mode " << o.mode << ": eigenvalue " << m.eigenvalues[o.mode] << " pN/nm, IPR " << m.ipr[o.mode]
              << "\n";
  }
  if (o.animate == 0) {
    io::write_vtk(o.out, in.network, in.mechanics, vo);
    std::cout << "wrote " << o.out << "\n";
    return 0;
  }
  // Oscillation x + A sin(2 pi i / N) v / max_bead |v| along the mode.
  double vmax = 0.0;
  for (std::size_t i = 0; i < dofs; i += 3)
    vmax = std::max(
        vmax, std::sqrt(vo.bead_vectors[i] * vo.bead_vectors[i] + vo.bead_vectors[i + 1] * vo.bead_vectors[i + 1] +
                        vo.bead_vectors[i + 2] * vo.bead_vectors[i + 2]));
  const auto x0 = in.network.positions();
  for (std::int64_t i = 0; i < o.animate; ++i) {
    const double s =
        o.amplitude / vmax * std::sin(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(o.animate));
    std::vector<double> x(x0);
    for (std::size_t k = 0; k < dofs; ++k) x[k] += s * vo.bead_vectors[k];
    sim::Network frame = in.network;
    frame.set_positions(x);
    io::write_vtk(outputs[static_cast<std::size_t>(i)], frame, in.mechanics, vo);
  }
  std::cout << "wrote " << outputs.size() << " frames " << outputs.front() << " ... " << outputs.back() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  app::configure_allocator();
  // Everything after a bare `--` goes to the PETSc/SLEPc options database.
  std::vector<std::string> petsc_args;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--") {
      petsc_args.assign(argv + i + 1, argv + argc);
      argc = i;
      break;
    }

  CLI::App app{"cytoquake: mechanical stability analysis of active cytoskeletal networks"};
  app.set_version_flag("--version", std::string("cytoquake ") + kVersion);
  app.require_subcommand(1);

  std::string net_path, cfg_path, out;
  bool as_json = false, force = false;

  auto* energy = app.add_subcommand("energy", "Energy of a network, per term, and its largest bead force");
  energy->add_option("network", net_path, "network JSON file")->required();
  energy->add_option("--config", cfg_path, "parameter file (TOML)");
  energy->add_flag("--json", as_json, "print one JSON object");

  double ftol = 0.0;
  std::int64_t max_iter = 0;
  std::string min_net;
  auto* minimize = app.add_subcommand("minimize", "Minimise the mechanical energy and write the minimised network");
  minimize->add_option("network", min_net, "network JSON file")->required();
  minimize->add_option("--out", out, "output network JSON file")->required();
  minimize->add_option("--config", cfg_path, "parameter file (TOML)");
  minimize->add_option("--ftol", ftol, "force tolerance F_T in pN (overrides the config)")->check(CLI::PositiveNumber);
  minimize->add_option("--max-iterations", max_iter, "iteration cap (overrides the config)")
      ->check(CLI::PositiveNumber);
  minimize->add_flag("--force", force, "overwrite an existing output file");
  minimize->add_flag("--json", as_json, "print one JSON object");

  sim::RandomNetworkSpec spec;
  std::uint64_t seed = 1;
  double box_side = 1000.0;
  auto* generate = app.add_subcommand("generate", "Write a reproducible random network");
  generate->add_option("--out", out, "output network JSON file")->required();
  generate->add_option("--seed", seed, "RNG seed")->capture_default_str();
  generate->add_option("--box", box_side, "cubic box side, nm")->capture_default_str()->check(CLI::PositiveNumber);
  generate->add_option("--filaments", spec.filaments, "number of filaments")->capture_default_str();
  generate->add_option("--cylinders", spec.cylinders_per_filament, "full cylinders per filament")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  generate->add_option("--linkers", spec.linkers, "bound alpha-actinin linkers")->capture_default_str();
  generate->add_option("--motors", spec.motors, "bound NMIIA minifilaments")->capture_default_str();
  generate->add_option("--hinge-sd", spec.hinge_angle_sd, "hinge deflection standard deviation, rad")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  generate->add_option("--config", cfg_path, "parameter file (TOML)");
  generate->add_flag("--force", force, "overwrite an existing output file");

  ModesOptions mo;
  auto* modes = app.add_subcommand("modes", "Hessian spectrum and mode measures of a network (-- PETSc options)");
  modes->add_option("input", mo.input, "network JSON file or HDF5 trajectory")->required();
  modes->add_option("--snapshot", mo.snapshot, "trajectory snapshots: I, A:B (half-open) or all (default: the last)");
  modes->add_option("--out", mo.out, "write the results as an HDF5 /stability table");
  modes->add_option("--config", mo.cfg_path, "parameter file (TOML)");
  modes->add_flag("--full", mo.spectrum.full, "full spectrum (the default up to 6000 dofs, else the 100 smallest)");
  modes->add_option("--nev", mo.spectrum.nev, "number of eigenpairs of a partial spectrum")->check(CLI::PositiveNumber);
  modes->add_option("--which", mo.spectrum.which, "with --nev: smallest (default), largest or target:X");
  modes->add_option("--interval", mo.spectrum.interval, "every eigenpair in A:B (pN/nm), by spectrum slicing");
  modes->add_option("--hessian", mo.hessian, "assembly: colored (default) or naive")
      ->check(CLI::IsMember({"colored", "naive"}));
  modes->add_option("--step", mo.step, "finite-difference step, nm")->capture_default_str()->check(CLI::PositiveNumber);
  modes->add_option("--lambda-t", mo.lambda_t, "soft/stiff threshold, pN/nm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  modes->add_option("--spacing-lambda-max", mo.spacing.lambda_max, "level spacings: modes below this, pN/nm")
      ->capture_default_str();
  modes->add_option("--spacing-ipr-min", mo.spacing.ipr_min, "level spacings: modes with IPR above this")
      ->capture_default_str();
  modes->add_option("--dos-bins", mo.dos_bins, "density-of-states bins")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  modes->add_option("--export-hessian", mo.export_hessian, "write the symmetrised Hessian (Matrix Market)");
  modes->add_flag("--force", mo.force, "overwrite an existing --export-hessian or --out file");
  modes->add_flag("--json", mo.as_json, "print one JSON object");

  std::string cc_input, cc_solvers = "slicing,krylovschur,lobpcg,lapack";
  std::int64_t cc_nev = 20;
  auto* cross = app.add_subcommand("crosscheck", "Compare eigensolvers on one Hessian (-- PETSc options)");
  std::string cc_snapshot;
  cross->add_option("input", cc_input, "network JSON file or HDF5 trajectory")->required();
  cross->add_option("--snapshot", cc_snapshot, "trajectory snapshot I (default: the last)");
  cross->add_option("--config", cfg_path, "parameter file (TOML)");
  cross->add_option("--nev", cc_nev, "number of smallest eigenpairs")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cross->add_option("--solvers", cc_solvers, "comma-separated: lapack, slicing, or SLEPc EPS types")
      ->capture_default_str();
  cross->add_flag("--json", as_json, "print one JSON object");

  ExportOptions eo;
  auto* exporter = app.add_subcommand("export", "Write a network as VTK (ParaView) or JSON, optionally with a mode");
  exporter->add_option("input", eo.input, "network JSON file or HDF5 trajectory")->required();
  exporter->add_option("--snapshot", eo.snapshot, "trajectory snapshots: I, or A:B for a VTK series (default: the last)");
  exporter->add_option("--out", eo.out, "output file (numbered with --animate)")->required();
  exporter->add_option("--format", eo.format, "vtk or json")->capture_default_str();
  exporter->add_option("--mode", eo.mode, "add mode K (0 = lowest eigenvalue) as point vectors");
  exporter->add_option("--animate", eo.animate, "write N frames oscillating along the mode")
      ->check(CLI::PositiveNumber);
  exporter->add_option("--amplitude", eo.amplitude, "largest bead displacement of the animation, nm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  exporter->add_option("--config", eo.cfg_path, "parameter file (TOML)");
  exporter->add_flag("--force", eo.force, "overwrite existing output files");

  app::SimulateOptions so;
  std::string stability_every, so_hessian = "colored";
  std::uint64_t so_seed = 0;
  double so_duration = 0.0, so_flush = 0.0;
  std::int64_t so_snap = 0;
  auto* simulate = app.add_subcommand("simulate", "Run the mechanochemical simulation into an HDF5 trajectory");
  simulate->add_option("condition", so.condition, "condition file (TOML: [mechanics] [minimizer] [chemistry] [run])");
  simulate->add_option("--out", so.out, "output trajectory (HDF5)");
  simulate->add_option("--resume", so.resume, "continue the run in this trajectory from its last checkpoint");
  auto* seed_opt = simulate->add_option("--seed", so_seed, "RNG seed (overrides run.seed)");
  auto* dur_opt = simulate->add_option("--duration", so_duration, "total simulated time, s (overrides run.duration)")
                      ->check(CLI::PositiveNumber);
  auto* snap_opt = simulate->add_option("--snapshot-every", so_snap, "cycles between snapshots (1: every cycle)")
                       ->check(CLI::PositiveNumber);
  auto* flush_opt = simulate->add_option("--flush-interval", so_flush, "wall seconds between flushes")
                        ->check(CLI::PositiveNumber);
  simulate->add_option("--stability", stability_every, "streaming stability analysis: every=N cycles");
  simulate->add_flag("--full", so.stability.options.spectrum.full, "stability: full spectrum");
  simulate->add_option("--nev", so.stability.options.spectrum.nev, "stability: eigenpairs of a partial spectrum")
      ->check(CLI::PositiveNumber);
  simulate->add_option("--which", so.stability.options.spectrum.which, "stability: smallest, largest or target:X");
  simulate->add_option("--interval", so.stability.options.spectrum.interval, "stability: eigenpairs in A:B (pN/nm)");
  simulate->add_option("--hessian", so_hessian, "stability: colored (default) or naive")
      ->check(CLI::IsMember({"colored", "naive"}));
  simulate->add_option("--step", so.stability.options.hessian.step, "stability: finite-difference step, nm")
      ->check(CLI::PositiveNumber);
  simulate->add_option("--lambda-t", so.stability.options.lambda_t, "stability: soft/stiff threshold, pN/nm")
      ->check(CLI::PositiveNumber);
  simulate->add_flag("--force", so.force, "overwrite an existing output trajectory");
  simulate->add_flag("--quiet", so.quiet, "no progress line");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*energy) return cmd_energy(net_path, cfg_path, as_json);
    if (*minimize) return cmd_minimize(min_net, out, cfg_path, ftol, max_iter, force, as_json);
    if (*modes) return cmd_modes(mo, petsc_args);
    if (*simulate) {
      if (*seed_opt) so.seed = so_seed;
      if (*dur_opt) so.duration = so_duration;
      if (*snap_opt) so.snapshot_every = so_snap;
      if (*flush_opt) so.flush_interval = so_flush;
      if (!stability_every.empty()) so.stability.every = app::StabilitySpec::parse_every(stability_every);
      so.stability.options.hessian.method = stability::hessian_method_from_string(so_hessian);
      return app::cmd_simulate(so, petsc_args);
    }
    if (*exporter) return cmd_export(eo, petsc_args);
    if (*cross) return cmd_crosscheck(cc_input, cfg_path, cc_snapshot, cc_nev, cc_solvers, as_json, petsc_args);
    if (*generate) {
      spec.box = {box_side, box_side, box_side};
      return cmd_generate(spec, seed, out, cfg_path, force);
    }
  } catch (const std::exception& e) {
    std::cerr << "cytoquake: error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitFailure;
}

// `cytoquake modes`: the stability analysis of network files and trajectory snapshots, printed
// and optionally written as a /stability table; several snapshots are shared among the
// processes of an MPI run.
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "apps/command_support.hpp"
#include "apps/record_transport.hpp"
#include "apps/commands.hpp"
#include "apps/inputs.hpp"
#include "apps/stability_spec.hpp"
#include "apps/work_sharing.hpp"
#include "cytoquake/version.hpp"
#include "io/matrix_market.hpp"
#include "io/run_file.hpp"
#include "io/trajectory.hpp"
#include "sim/mechanics/force_field.hpp"
#include "stability/analysis.hpp"
#include "stability/slepc_session.hpp"
#include "stability/spacings.hpp"

namespace cytoquake::app {

namespace {

using nlohmann::json;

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

// One JSON object per configuration: every column of its /stability record under the same
// name (one vocabulary; NaN as null), the ragged arrays too, and what only the command
// knows (which input, how it was solved).
json analysis_json(const InputConfiguration& in, const stability::ConfigurationAnalysis& a, const ModesOptions& o,
                   const io::Record& rec) {
  static const io::TableSchema table = io::run_schema().table(io::kStabilityTable);
  auto number = [](double v) { return std::isnan(v) ? json(nullptr) : json(v); };
  const bool snapshot = in.snapshot >= 0;
  json j{{"input", in.label}, {"snapshot", snapshot ? json(in.snapshot) : json(nullptr)}};
  std::size_t nf = 0, ni = 0, naf = 0, nai = 0;
  for (const auto& c : table.scalars) {
    if (c.type == io::ColumnType::Float64) j[c.name] = number(rec.f.at(nf++));
    else j[c.name] = rec.i.at(ni++);
  }
  for (const auto& c : table.arrays) {
    if (c.type == io::ColumnType::Float64) j[c.name] = doubles_json(rec.af.at(naf++));
    else j[c.name] = rec.ai.at(nai++);
  }
  // A network file has no cycle or time.
  if (!snapshot) j["cycle"] = j["t"] = nullptr;
  j["spectrum"] = a.request.describe();
  j["solver"] = a.modes.solver;
  j["lambda_T"] = o.lambda_t;
  j["spacing_lambda_max"] = a.spacing_selection.lambda_max;
  j["spacing_ipr_min"] = a.spacing_selection.ipr_min;
  j["hessian_method"] = std::string(stability::to_string(o_method(o)));
  j["hessian_step_nm"] = o.step;
  j["hessian_colors"] = a.hessian.colors;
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
     << "  unstable " << c.unstable << ", soft " << c.soft << ", stiff " << c.stiff;
  if (m.eigenvalues.size() < h.dofs())
    os << " (whole spectrum, by inertia; among the " << m.eigenvalues.size() << " computed pairs " << c.computed_unstable
       << ", " << c.computed_soft << ", " << c.computed_stiff << ")";
  const auto& pooled = sp.pooled;
  const auto& largest = sp.largest;
  const auto& study = a.study_spacing;
  os << "\n  mean IPR of stable modes " << fixed(c.mean_ipr_stable, 3) << ", geometric mean of stable eigenvalues "
     << or_na(c.geometric_mean_stable) << " pN/nm" << (m.eigenvalues.size() < h.dofs() ? " (computed pairs)" : "")
     << "\n  level spacings (Poisson: mean ratio " << stability::kPoissonMeanRatio << "; GOE: "
     << stability::kGoeMeanRatio << "), soft delocalised modes above " << sp.lambda_floor << " pN/nm:\n"
     << "    pooled over " << sp.pooled_components << " components: " << pooled.spacings.size()
     << " unfolded spacings, mean ratio " << or_na(pooled.mean_ratio) << ", KS distance to Poisson "
     << or_na(pooled.ks_poisson) << ", to Wigner-Dyson " << or_na(pooled.ks_wigner) << "\n"
     << "    largest component: " << largest.spacings.size() << " spacings, mean ratio " << or_na(largest.mean_ratio)
     << ", KS " << or_na(largest.ks_poisson) << " / " << or_na(largest.ks_wigner) << "\n"
     << "    the study's recipe (whole network, global mean): " << study.spacings.size() << " spacings, mean ratio "
     << or_na(study.mean_ratio) << ", KS " << or_na(study.ks_poisson) << " / " << or_na(study.ks_wigner) << "\n";
  if (!m.eigenvalues.empty())
    os << "  lowest eigenvalue " << m.eigenvalues.front() << ", highest " << m.eigenvalues.back() << " pN/nm\n";
  if (p)
    os << "  motion to the next cycle: lambda_P = " << or_na(p->lambda_p) << " pN/nm, d^T H d = " << p->dHd
       << ", captured weight " << p->captured_weight << ", n_soft/n_stiff = " << or_na(p->soft_stiff_ratio) << "\n";
}

}  // namespace

int cmd_modes(const ModesOptions& o, const std::vector<std::string>& petsc_args) {
  stability::AnalysisOptions ao;
  ao.hessian = {stability::hessian_method_from_string(o.hessian), o.step};
  ao.spectrum = o.spectrum.request();
  ao.lambda_t = o.lambda_t;
  ao.spacing = o.spacing;
  ao.component_spacing = o.component_spacing;
  ao.distributed_dofs = o.distributed_dofs;
  ao.dos_bins = o.dos_bins;
  if (!o.export_hessian.empty()) refuse_overwrite(o.export_hessian, o.force);
  if (!o.out.empty()) refuse_overwrite(o.out, o.force);
  const auto inputs = load_inputs(o.input, o.cfg_path, o.snapshot);
  if (!o.export_hessian.empty() && inputs.size() != 1)
    throw UsageError("--export-hessian needs exactly one configuration (--snapshot I)");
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
  if (o.distributed_dofs_given && primary && (session.size() == 1 || inputs.size() > 1))
    std::cerr << "cytoquake: warning: --distributed-dofs has no effect "
              << (session.size() == 1 ? "on one process" : "when several snapshots are spread over the processes")
              << "\n";
  if (!primary) std::cout.setstate(std::ios::failbit);
  std::optional<io::TrajectoryWriter> writer;
  const io::TrajectorySchema schema{{io::run_schema().table(io::kStabilityTable)}};
  if (!o.out.empty() && primary)
    writer.emplace(o.out, schema,
                   io::Attributes{{"source", o.input},
                                  {"program_version", std::string("cytoquake ") + kVersion},
                                  {"run_format_version", io::kRunFormatVersion},  // the /stability columns
                                  {"stability", [&] {
                                     StabilitySpec spec;
                                     spec.spectrum = o.spectrum;
                                     spec.options = ao;
                                     spec.store_full = o.store == "full";
                                     return spec.describe();
                                   }()},
                                  {"units", io::kUnitsAttribute}},
                   o.force);
  // Several snapshots under mpirun: each process analyses every P-th one on its own (local
  // solves), and process 0 collects, prints and writes them in order as they complete. One
  // configuration: its components are shared out among the processes (the largest solved by
  // all together from --distributed-dofs on).
  const bool spread = session.size() > 1 && inputs.size() > 1;
  ao.local = spread;
  bool all_converged = true;
  // Per input: JSON {converged, record, text}.
  const auto work = [&](std::size_t k) {
    const auto& in = inputs[k];
    sim::ForceField ff(in.network, in.mechanics);
    const auto x = in.network.positions();
    const stability::ConfigurationAnalysis a =
        naming_input(in.label, [&] { return stability::analyze_configuration(ff, x, ao); });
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
    const io::Record rec = stability_record(a, in.cycle, in.t, p, o.store == "full");
    std::ostringstream text;
    if (o.as_json) text << analysis_json(in, a, o, rec).dump() << "\n";
    else print_analysis(text, in.label, a, o, p);
    return json{{"converged", a.modes.converged == a.modes.requested}, {"record", record_json(rec)}, {"text", text.str()}}
        .dump();
  };
  const auto deliver = [&](std::size_t, const std::string& result) {
    const json r = json::parse(result);
    std::cout << r["text"].get<std::string>() << std::flush;
    if (writer) writer->append(0, record_from_json(r["record"]));
    all_converged = all_converged && r["converged"].get<bool>();
  };
  run_items(session, inputs.size(), spread, work, deliver);
  if (writer) {
    try {
      writer->flush();
    } catch (const std::exception& e) {
      // The output holds no record yet: an empty file would pass for a finished analysis.
      writer->discard_pending();
      writer.reset();
      io::remove_trajectory(o.out);
      throw std::runtime_error(std::string(e.what()) + "; the incomplete output " + o.out + " was removed");
    }
    std::cout.clear();
    if (!o.as_json && primary) std::cout << "wrote " << o.out << " (" << inputs.size() << " configurations)\n";
  }
  return all_converged ? 0 : kExitNotConverged;
}

}  // namespace cytoquake::app

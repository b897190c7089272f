// `cytoquake export`: networks and trajectory snapshots as VTK (ParaView) or network JSON,
// optionally with a mode as point vectors or an animation along it.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "apps/command_support.hpp"
#include "apps/commands.hpp"
#include "apps/inputs.hpp"
#include "io/network_json.hpp"
#include "io/vtk.hpp"
#include "sim/mechanics/force_field.hpp"
#include "stability/hessian.hpp"
#include "stability/modes.hpp"
#include "stability/slepc_session.hpp"

namespace cytoquake::app {

namespace {

using nlohmann::json;

// "out.vtk" -> "out_0007.vtk"
std::string numbered(const std::string& path, std::int64_t i) {
  const std::filesystem::path p(path);
  char idx[32];
  std::snprintf(idx, sizeof idx, "_%04lld", static_cast<long long>(i));
  return (p.parent_path() / (p.stem().string() + idx + p.extension().string())).string();
}

// The format: --format, else the extension of --out.
std::string output_format(const ExportOptions& o) {
  if (!o.format.empty()) {
    if (o.format != "vtk" && o.format != "json") throw UsageError("--format must be vtk or json");
    return o.format;
  }
  const std::string ext = std::filesystem::path(o.out).extension().string();
  if (ext == ".vtk") return "vtk";
  if (ext == ".json") return "json";
  throw UsageError("--out " + o.out + ": the extension does not say the format (.vtk or .json); give --format vtk|json");
}

// ParaView's series file of numbered frames "out_0000.vtk" ...: "out.vtk.series" beside them.
std::string series_path(const std::string& out) { return out + ".series"; }

}  // namespace

int cmd_export(const ExportOptions& eo, const std::vector<std::string>& petsc_args) {
  ExportOptions o = eo;
  o.format = output_format(eo);
  if (o.format == "json" && (o.mode >= 0 || o.animate > 0))
    throw UsageError("--mode and --animate need --format vtk");
  if (o.animate > 0 && o.mode < 0) throw UsageError("--animate needs --mode K");
  const auto inputs = load_inputs(o.input, o.cfg_path, o.snapshot);
  if (inputs.size() > 1 && o.format != "vtk")
    throw UsageError("--snapshot A:B writes a numbered VTK series; use --format vtk (or one snapshot)");
  if (inputs.size() > 1 && o.mode >= 0) throw UsageError("--mode needs one configuration (--snapshot I)");
  std::vector<std::string> outputs;
  const std::int64_t frames = o.animate > 0 ? o.animate : static_cast<std::int64_t>(inputs.size());
  if (frames > 1)
    for (std::int64_t i = 0; i < frames; ++i) outputs.push_back(numbered(o.out, i));
  else
    outputs.push_back(o.out);
  if (frames > 1) outputs.push_back(series_path(o.out));
  for (const auto& p : outputs) refuse_overwrite(p, o.force);
  if (frames > 1) outputs.pop_back();
  if (o.format == "json") {
    // The input's meta goes through unchanged; export adds what it wrote from.
    const auto& in = inputs.front();
    json meta = in.meta;
    meta["export"] = {{"source", in.label}};
    if (in.snapshot >= 0) {
      meta["export"]["cycle"] = in.cycle;
      meta["export"]["t_s"] = in.t;
    }
    io::write_network(o.out, {in.network, meta});
    std::cout << "wrote " << o.out << "\n";
    return 0;
  }
  // Frames of a series, named relative to the series file beside them.
  auto write_series = [&](const std::vector<double>& times) {
    std::vector<io::SeriesFrame> frames_out;
    for (std::size_t i = 0; i < outputs.size(); ++i)
      frames_out.push_back({std::filesystem::path(outputs[i]).filename().string(), times[i]});
    io::write_vtk_series(series_path(o.out), frames_out);
    std::cout << "wrote " << outputs.size() << " frames " << outputs.front() << " ... " << outputs.back() << " and "
              << series_path(o.out) << "\n";
  };
  io::VtkOptions vo;
  if (inputs.size() > 1) {
    std::vector<double> times;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      vo.title = "cytoquake " + inputs[i].label;
      io::write_vtk(outputs[i], inputs[i].network, inputs[i].mechanics, vo);
      times.push_back(inputs[i].t);
    }
    write_series(times);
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
  std::vector<double> phases;  // the series' times: the frame's phase in periods
  for (std::int64_t i = 0; i < o.animate; ++i) {
    phases.push_back(static_cast<double>(i) / static_cast<double>(o.animate));
    const double s =
        o.amplitude / vmax * std::sin(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(o.animate));
    std::vector<double> x(x0);
    for (std::size_t k = 0; k < dofs; ++k) x[k] += s * vo.bead_vectors[k];
    sim::Network frame = in.network;
    frame.set_positions(x);
    io::write_vtk(outputs[static_cast<std::size_t>(i)], frame, in.mechanics, vo);
  }
  write_series(phases);
  return 0;
}

}  // namespace cytoquake::app

#include "io/vtk.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "sim/core/tensions.hpp"

namespace cytoquake::io {

namespace {

void append_number(std::string& out, double v) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.17g", v);
  out.append(buf, static_cast<std::size_t>(n));
}

}  // namespace

std::string format_vtk(const sim::Network& net, const sim::MechanicsParams& params, const VtkOptions& opt) {
  const std::size_t nb = net.num_beads();
  if (!opt.bead_vectors.empty() && opt.bead_vectors.size() != 3 * nb)
    throw std::invalid_argument("format_vtk: bead vectors need 3 values per bead (" + std::to_string(3 * nb) +
                                "), got " + std::to_string(opt.bead_vectors.size()));
  std::vector<sim::Vec3> pts;
  pts.reserve(nb + 2 * (net.linkers.size() + net.motors.size()));
  for (const auto& f : net.filaments) pts.insert(pts.end(), f.beads.begin(), f.beads.end());
  for (const auto& l : net.linkers) {
    pts.push_back(sim::site_position(net, l.a));
    pts.push_back(sim::site_position(net, l.b));
  }
  for (const auto& m : net.motors) {
    pts.push_back(sim::site_position(net, m.a));
    pts.push_back(sim::site_position(net, m.b));
  }
  std::string out = "# vtk DataFile Version 3.0\n" + opt.title + "\nASCII\nDATASET POLYDATA\n";
  out += "POINTS " + std::to_string(pts.size()) + " double\n";
  for (const auto& p : pts) {
    append_number(out, p.x);
    out += ' ';
    append_number(out, p.y);
    out += ' ';
    append_number(out, p.z);
    out += '\n';
  }
  // One line cell per cylinder, so that each cylinder carries its own tension.
  const sim::ElementTensions t = sim::element_tensions(net, params);
  std::vector<double> tension = t.cylinders;
  tension.insert(tension.end(), t.linkers.begin(), t.linkers.end());
  tension.insert(tension.end(), t.motors.begin(), t.motors.end());
  std::vector<int> type;
  std::string lines;
  std::size_t ncells = 0, size = 0, bead = 0;
  for (const auto& f : net.filaments) {
    for (std::size_t c = 0; c + 1 < f.beads.size(); ++c) {
      lines += "2 " + std::to_string(bead + c) + " " + std::to_string(bead + c + 1) + "\n";
      type.push_back(0);
      ++ncells;
      size += 3;
    }
    bead += f.beads.size();
  }
  std::size_t p = nb;
  for (std::size_t i = 0; i < net.linkers.size(); ++i) {
    lines += "2 " + std::to_string(p) + " " + std::to_string(p + 1) + "\n";
    type.push_back(1);
    p += 2;
    ++ncells;
    size += 3;
  }
  for (std::size_t i = 0; i < net.motors.size(); ++i) {
    lines += "2 " + std::to_string(p) + " " + std::to_string(p + 1) + "\n";
    type.push_back(2);
    p += 2;
    ++ncells;
    size += 3;
  }
  out += "LINES " + std::to_string(ncells) + " " + std::to_string(size) + "\n" + lines;
  out += "CELL_DATA " + std::to_string(ncells) + "\n";
  out += "SCALARS tension_pN double 1\nLOOKUP_TABLE default\n";
  for (double t : tension) {
    append_number(out, t);
    out += '\n';
  }
  out += "SCALARS element_type int 1\nLOOKUP_TABLE default\n";
  for (int t : type) out += std::to_string(t) + "\n";
  if (!opt.bead_vectors.empty()) {
    out += "POINT_DATA " + std::to_string(pts.size()) + "\nVECTORS " + opt.vector_name + " double\n";
    for (std::size_t i = 0; i < pts.size(); ++i) {
      for (int d = 0; d < 3; ++d) {
        append_number(out, i < nb ? opt.bead_vectors[3 * i + d] : 0.0);  // site points carry none
        out += d < 2 ? ' ' : '\n';
      }
    }
  }
  return out;
}

void write_vtk(const std::string& path, const sim::Network& net, const sim::MechanicsParams& params,
               const VtkOptions& opt) {
  write_file_atomic(path, format_vtk(net, params, opt));
}

std::string format_vtk_series(const std::vector<SeriesFrame>& frames) {
  nlohmann::json files = nlohmann::json::array();
  for (const auto& f : frames) files.push_back({{"name", f.file}, {"time", f.time}});
  return nlohmann::json{{"file-series-version", "1.0"}, {"files", files}}.dump(1) + "\n";
}

void write_vtk_series(const std::string& path, const std::vector<SeriesFrame>& frames) {
  write_file_atomic(path, format_vtk_series(frames));
}

}  // namespace cytoquake::io

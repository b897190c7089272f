#pragma once
// Legacy VTK PolyData (ASCII) for ParaView: filaments as polylines through their beads,
// linkers and motors as two-point lines between their binding sites, the tension of every
// cell (cylinder segments, linkers, motors; pN, > 0 stretched) as cell data, a cell-type
// field (0 filament, 1 linker, 2 motor), and optionally a vector per bead (a mode's
// eigenvector, the soft-mode overlay of the reference study's first figure).
#include <span>
#include <string>
#include <vector>

#include "sim/core/network.hpp"
#include "sim/core/mechanics_params.hpp"

namespace cytoquake::io {

struct VtkOptions {
  std::string title = "cytoquake network";
  std::vector<double> bead_vectors;  ///< 3 per bead (dof order), or empty
  std::string vector_name = "mode";
};

/// The document text. Points: every bead (dof order), then the two site points of every
/// linker, then of every motor.
std::string format_vtk(const sim::Network& net, const sim::MechanicsParams& params, const VtkOptions& opt = {});
/// Atomic write.
void write_vtk(const std::string& path, const sim::Network& net, const sim::MechanicsParams& params,
               const VtkOptions& opt = {});

/// One frame of a series: its file (named relative to the series file) and its time.
struct SeriesFrame {
  std::string file;
  double time = 0.0;
};

/// ParaView's file-series description of legacy VTK frames, `NAME.vtk.series` (JSON:
/// {"file-series-version": "1.0", "files": [{"name": ..., "time": ...}]}), which gives a
/// series its times; a .pvd collection lists XML datasets only. Atomic write.
std::string format_vtk_series(const std::vector<SeriesFrame>& frames);
void write_vtk_series(const std::string& path, const std::vector<SeriesFrame>& frames);

}  // namespace cytoquake::io

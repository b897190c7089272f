#pragma once
// Helpers the commands share: the parameter file, output files that must not be clobbered,
// number formatting, and errors that name their input.
#include <cmath>
#include <ostream>
#include <string>

#include <stdexcept>

#include "io/config_toml.hpp"
#include "sim/mechanics/force_field.hpp"

namespace cytoquake::app {

/// The parameter file, or the defaults for an empty path.
io::Config load_config(const std::string& path);
/// Checked before any work: an existing output needs --force, and its directory must exist.
void refuse_overwrite(const std::string& path, bool force);
/// Whether mpirun (OpenMPI) or a PMI launcher (MPICH, Slurm's srun) started this process as
/// one of several, known before MPI is initialised.
bool launched_on_several_processes();
/// v in fixed notation with prec decimals; "n/a" for NaN.
std::string fixed(double v, int prec = 6);

/// Streams a value that may be undefined: "n/a" for NaN, else v in the stream's format.
struct OrNa {
  double v;
};
inline std::ostream& operator<<(std::ostream& os, OrNa x) {
  if (std::isnan(x.v)) return os << "n/a";
  return os << x.v;
}
inline OrNa or_na(double v) { return {v}; }

/// Runs f(); a non-finite energy or force (overlapping cylinders, say) is reported with the
/// input it came from.
template <class F>
auto naming_input(const std::string& input, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const sim::NonFiniteEnergy& e) {
    throw std::runtime_error(input + ": " + e.what());
  }
}

}  // namespace cytoquake::app

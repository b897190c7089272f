#include "sim/run/memory_estimate.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "sim/chemistry/chemistry_params.hpp"

namespace cytoquake::sim {

namespace {
// Measured with /usr/bin/time -v on one-cycle runs varying one size at a time
// (docs/reliability.md, "Memory"); rounded up.
constexpr double kBaseBytes = 48.0 * 1024 * 1024;  // program, libraries, HDF5, a small network
constexpr double kBytesPerCompartment = 6.6 * 1024;
constexpr double kBytesPerLinkerSlot = 360.0;
constexpr double kBytesPerMotorSlot = 700.0;
// At the quasi-steady state of a 2000 s C33 run (bench/soak_memory.py): (55.9 - 42.0) MiB
// over 496 cylinders, with their neighbour lists, binding-site pairs and trajectory buffers.
constexpr double kBytesPerCylinder = 28.0 * 1024;

std::string count_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}
}  // namespace

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) bytes /= 1024.0, ++u;
  char buf[48];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buf;
}

MemoryEstimate estimate_memory(const SimulationParams& p) {
  MemoryEstimate e;
  const double per_side = p.run.box_size / p.chemistry.compartment_size;
  e.compartments = per_side * per_side * per_side;
  const double copies_per_uM = copies_per_micromolar(p.chemistry.compartment_size) * e.compartments;
  e.linker_slots = p.chemistry.linker_concentration * copies_per_uM;
  e.motor_slots = p.chemistry.motor_concentration * copies_per_uM;
  // Every monomer in full cylinders, plus a partial cylinder at each end of every filament.
  e.cylinders = 2.0 * static_cast<double>(p.run.filaments) +
                p.chemistry.actin_concentration * copies_per_uM / static_cast<double>(p.mechanics.cylinder_monomers);
  e.bytes = kBaseBytes + e.compartments * kBytesPerCompartment + e.linker_slots * kBytesPerLinkerSlot +
            e.motor_slots * kBytesPerMotorSlot + e.cylinders * kBytesPerCylinder;
  return e;
}

std::string MemoryEstimate::breakdown() const {
  return count_text(compartments) + " compartments x " + format_bytes(kBytesPerCompartment) + " + " +
         count_text(linker_slots) + " linker copies x " + format_bytes(kBytesPerLinkerSlot) + " + " +
         count_text(motor_slots) + " motor copies x " + format_bytes(kBytesPerMotorSlot) + " + " +
         count_text(cylinders) + " cylinders (every actin monomer polymerised) x " + format_bytes(kBytesPerCylinder) +
         " + " + format_bytes(kBaseBytes);
}

double available_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  double avail = pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
  struct rlimit rl {};
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
    const auto as = static_cast<double>(rl.rlim_cur);
    if (avail == 0.0 || as < avail) avail = as;
  }
  return avail;
}

}  // namespace cytoquake::sim

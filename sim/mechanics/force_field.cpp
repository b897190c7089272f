#include "sim/mechanics/force_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>

#include "sim/mechanics/terms/boundary_repulsion.hpp"
#include "sim/mechanics/terms/excluded_volume.hpp"
#include "sim/mechanics/terms/filament_bending.hpp"
#include "sim/mechanics/terms/filament_stretching.hpp"
#include "sim/mechanics/terms/linker_stretching.hpp"
#include "sim/mechanics/terms/motor_stretching.hpp"

namespace cytoquake::sim {

ForceField::ForceField(const Network& net, const MechanicsParams& params)
    : params_(params), num_beads_(net.num_beads()) {
  params_.validate();
  bead_filament_.reserve(num_beads_);
  for (std::size_t f = 0; f < net.filaments.size(); ++f)
    bead_filament_.insert(bead_filament_.end(), net.filaments[f].beads.size(), static_cast<std::uint32_t>(f));
  terms_.push_back(std::make_unique<FilamentStretching>(net, params_));
  terms_.push_back(std::make_unique<FilamentBending>(net, params_));
  terms_.push_back(std::make_unique<LinkerStretching>(net, params_));
  terms_.push_back(std::make_unique<MotorStretching>(net, params_));
  auto ev = std::make_unique<ExcludedVolume>(net, params_);
  excluded_volume_ = ev.get();
  terms_.push_back(std::move(ev));
  auto boundary = std::make_unique<BoundaryRepulsion>(net, params_);
  boundary_ = boundary.get();
  terms_.push_back(std::move(boundary));
}

void ForceField::check_size(std::span<const double> x) const {
  if (x.size() != num_dofs())
    throw std::invalid_argument("ForceField: expected " + std::to_string(num_dofs()) + " coordinates, got " +
                                std::to_string(x.size()));
}

void ForceField::update(std::span<const double> x) {
  check_size(x);
  for (auto& t : terms_) t->update(x);
}

bool ForceField::adopt_neighbor_lists(const ForceField& other) {
  return excluded_volume_->adopt_neighbors(*other.excluded_volume_);
}

void ForceField::report_non_finite(const ForceTerm& t, std::span<const double> x) const {
  for (std::size_t e = 0; e < t.num_elements(); ++e) {
    const double u = t.element_energy(x, e);
    if (!std::isfinite(u)) {
      std::ostringstream os;
      os << "non-finite energy (" << u << ") in term '" << t.name() << "', element " << e << " ("
         << t.describe_element(e) << ")";
      throw NonFiniteEnergy(os.str());
    }
  }
  throw NonFiniteEnergy("non-finite energy in term '" + std::string(t.name()) + "' (forces)");
}

double ForceField::energy(std::span<const double> x) {
  update(x);
  double u = 0.0;
  for (const auto& t : terms_) {
    const double ut = t->energy(x);
    if (!std::isfinite(ut)) report_non_finite(*t, x);
    u += ut;
  }
  return u;
}

double ForceField::energy_and_forces(std::span<const double> x, std::span<double> f) {
  update(x);
  check_size(f);
  std::fill(f.begin(), f.end(), 0.0);
  double u = 0.0;
  last_x_.clear();
  last_terms_.clear();
  for (const auto& t : terms_) {
    const double ut = t->add_forces(x, f);
    if (!std::isfinite(ut)) report_non_finite(*t, x);
    u += ut;
    last_terms_.push_back(ut);
  }
  for (double v : f)
    if (!std::isfinite(v)) {
      // Finite energy with non-finite forces: find the element responsible.
      std::vector<double> g(f.size(), 0.0);
      for (const auto& t : terms_)
        for (std::size_t e = 0; e < t->num_elements(); ++e) {
          t->add_element_forces(x, e, g);
          bool bad = false;
          const ElementBeads eb = t->element_beads(e);
          for (auto b : eb.beads())
            for (int d = 0; d < 3; ++d) {
              bad = bad || !std::isfinite(g[3 * b + d]);
              g[3 * b + d] = 0.0;
            }
          if (bad)
            throw NonFiniteEnergy("non-finite force in term '" + std::string(t->name()) + "', element " +
                                  std::to_string(e) + " (" + t->describe_element(e) + ")");
        }
      throw NonFiniteEnergy("non-finite force");
    }
  last_x_.assign(x.begin(), x.end());
  return u;
}

std::vector<TermEnergy> ForceField::energy_by_term(std::span<const double> x) {
  update(x);
  std::vector<TermEnergy> out;
  if (!x.empty() && last_x_.size() == x.size() &&
      std::memcmp(last_x_.data(), x.data(), x.size() * sizeof(double)) == 0) {
    for (std::size_t i = 0; i < terms_.size(); ++i) out.push_back({std::string(terms_[i]->name()), last_terms_[i]});
    return out;
  }
  for (const auto& t : terms_) {
    const double ut = t->energy(x);
    if (!std::isfinite(ut)) report_non_finite(*t, x);
    out.push_back({std::string(t->name()), ut});
  }
  return out;
}

}  // namespace cytoquake::sim

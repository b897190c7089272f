#include "sim/chemistry/compartments.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "sim/chemistry/uniform_index.hpp"

namespace cytoquake::sim {

namespace {
constexpr double kWholeCompartmentTolerance = 1e-9;
}

CompartmentGrid::CompartmentGrid(const std::array<double, 3>& box, double side) : side_(side) {
  if (!(side > 0.0)) throw std::invalid_argument("compartment size must be > 0 nm");
  for (int d = 0; d < 3; ++d) {
    const double m = box[d] / side;
    const double r = std::round(m);
    if (r < 1.0 || std::abs(m - r) > kWholeCompartmentTolerance * m)
      throw std::invalid_argument("box side " + std::to_string(box[d]) + " nm is not a whole number of " +
                                  std::to_string(side) + " nm compartments");
    n_[d] = static_cast<std::size_t>(r);
  }
  nbr_start_.assign(size() + 1, 0);
  for (std::size_t c = 0; c < size(); ++c) {
    const auto x = coords(c);
    for (int d = 0; d < 3; ++d)
      for (int dir = -1; dir <= 1; dir += 2) {
        if (dir < 0 && x[d] == 0) continue;
        if (dir > 0 && x[d] + 1 == n_[d]) continue;
        auto y = x;
        y[d] = dir < 0 ? y[d] - 1 : y[d] + 1;
        nbr_.push_back(static_cast<std::uint32_t>((y[0] * n_[1] + y[1]) * n_[2] + y[2]));
      }
    nbr_start_[c + 1] = nbr_.size();
  }
}

std::array<std::size_t, 3> CompartmentGrid::coords(std::size_t c) const {
  return {c / (n_[1] * n_[2]), (c / n_[2]) % n_[1], c % n_[2]};
}

void CompartmentGrid::compartments_in_box(const Vec3& lo, const Vec3& hi, std::vector<std::uint32_t>& out) const {
  // index_of is monotonic in each coordinate.
  const auto from = coords(index_of(lo)), to = coords(index_of(hi));
  out.clear();
  for (std::size_t x = from[0]; x <= to[0]; ++x)
    for (std::size_t y = from[1]; y <= to[1]; ++y)
      for (std::size_t z = from[2]; z <= to[2]; ++z) out.push_back(static_cast<std::uint32_t>((x * n_[1] + y) * n_[2] + z));
}

std::size_t CompartmentGrid::index_of(const Vec3& p) const {
  std::size_t k[3];
  for (int d = 0; d < 3; ++d) {
    const double v = p[d] / side_;
    k[d] = v <= 0.0 ? 0 : std::min(n_[d] - 1, static_cast<std::size_t>(v));
  }
  return (k[0] * n_[1] + k[1]) * n_[2] + k[2];
}

DiffusionSystem::DiffusionSystem(const CompartmentGrid& grid, std::vector<double> rates,
                                 std::vector<std::vector<std::int64_t>> copies, std::mt19937_64& rng)
    : grid_(grid), rate_(std::move(rates)), copies_(std::move(copies)), rng_(rng) {
  if (rate_.size() != copies_.size()) throw std::invalid_argument("DiffusionSystem: one rate per species");
  for (const auto& c : copies_)
    if (c.size() != grid.size()) throw std::invalid_argument("DiffusionSystem: one copy number per compartment");
  degree_.resize(grid.size());
  for (std::size_t c = 0; c < grid.size(); ++c) degree_[c] = static_cast<double>(grid.neighbors(c).size());
}

void DiffusionSystem::fire(std::size_t r) {
  const std::size_t s = r / grid_.size(), c = r % grid_.size();
  auto& n = copies_[s];
  const auto nbrs = grid_.neighbors(c);
  if (n[c] <= 0 || nbrs.empty()) throw std::logic_error("diffusion from an empty or isolated compartment");
  const std::size_t to = nbrs[uniform_index(rng_, nbrs.size())];
  --n[c];
  ++n[to];
  hop_ = {s, c, to};
}

std::span<const std::uint32_t> DiffusionSystem::dependents(std::size_t) const {
  deps_ = {static_cast<std::uint32_t>(reaction(hop_.species, hop_.from)),
           static_cast<std::uint32_t>(reaction(hop_.species, hop_.to))};
  return deps_;
}

void DiffusionSystem::add_copies(std::size_t species, std::size_t c, std::int64_t delta) {
  auto& n = copies_.at(species).at(c);
  if (n + delta < 0) throw std::logic_error("copy number of species " + std::to_string(species) + " would become negative");
  n += delta;
}

std::int64_t DiffusionSystem::total(std::size_t species) const {
  std::int64_t t = 0;
  for (auto v : copies_[species]) t += v;
  return t;
}

}  // namespace cytoquake::sim

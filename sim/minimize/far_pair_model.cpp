#include "sim/minimize/far_pair_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sim/core/vec3.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/core/segment_distance.hpp"
#include "sim/mechanics/terms/excluded_volume.hpp"
#include "sim/mechanics/pair_memo.hpp"

namespace cytoquake::sim {

FarPairModel::FarPairModel(ForceField& ff, std::span<const double> x0, double far_distance, double min_distance,
                           const PairMemo* memo)
    : ff_(&ff),
      far_distance_(far_distance),
      min_distance_(min_distance),
      x0_(x0.begin(), x0.end()),
      forces0_(x0.size(), 0.0),
      scratch_(x0.size(), 0.0),
      moved_(x0.size() / 3, 0.0) {
  if (x0.size() != ff.num_dofs())
    throw std::invalid_argument("FarPairModel: expected " + std::to_string(ff.num_dofs()) + " coordinates, got " +
                                std::to_string(x0.size()));
  if (!(min_distance >= 0.0) || !(far_distance > min_distance))
    throw std::invalid_argument("FarPairModel: need 0 <= min_distance < far_distance (nm)");
  ff.update(x0);  // the excluded-volume pairs of x0
  ev_ = &ff.excluded_volume();
  double u = 0.0;
  for (const auto& t : ff.terms()) {
    double ut = 0.0;
    if (t.get() != ev_) {
      ut = t->add_forces(x0, forces0_);
    } else {
      built_.reserve(ev_->num_elements());
      built_beads_.reserve(ev_->num_elements());
      std::size_t cursor = 0;
      // In element order, as the term's own sum: the same energy to the last bit. The model
      // (which pairs are far, their linear shares) is made from these results only when it
      // is used (build_model): most exact evaluations end a minimisation.
      for (std::size_t e = 0; e < ev_->num_elements(); ++e) {
        const std::array<std::uint32_t, 4> beads = ev_->element_beads(e).index;
        PairMemo::Entry& b = built_.emplace_back();
        b.y = PairMemo::coords_of(x0, beads);
        if (const PairMemo::Entry* hit = memo != nullptr ? memo->find(b.y, cursor) : nullptr) {
          b.grad = hit->grad;
          b.energy = hit->energy;
          b.distance = hit->distance;
        } else {
          b.energy = evaluate(x0, e, beads, b.grad);
          b.distance = pair_distance(b.y);
        }
        built_beads_.push_back(beads);
        ut += b.energy;
        for (std::size_t k = 0; k < 4; ++k)
          for (std::size_t c = 0; c < 3; ++c) forces0_[3 * beads[k] + c] -= b.grad[3 * k + c];
      }
    }
    term_energies0_.push_back(ut);
    u += ut;
  }
  bool finite = std::isfinite(u);
  for (double v : forces0_) finite = finite && std::isfinite(v);
  if (!finite) {
    std::vector<double> f(x0.size());
    ff.energy_and_forces(x0, f);  // throws the error that names the element
    throw NonFiniteEnergy("FarPairModel: non-finite energy or forces at the starting point");
  }
  energy0_ = u;
}

void FarPairModel::build_model() const {
  if (modelled_) return;
  if (stored_) throw std::logic_error("FarPairModel: the pair results were moved to a memo (store)");
  modelled_ = true;
  g_far_.assign(x0_.size(), 0.0);
  far_.reserve(built_.size());
  rooms_.reserve(built_.size());
  for (std::size_t e = 0; e < built_.size(); ++e) {
    const PairMemo::Entry& b = built_[e];
    if (b.distance < far_distance_ || !std::isfinite(b.energy)) {
      near_.push_back(e);
      continue;
    }
    FarPair p;
    p.element = e;
    p.beads = built_beads_[e];
    p.y = b.y;  // = x0 at the pair's beads: finish() with no offsets and no shift
    p.g = b.grad;
    p.offset = {0.0, 0.0, 0.0, 0.0};
    p.c = b.energy;
    p.inv_room = 1.0 / (b.distance - min_distance_);
    far_.push_back(p);
    rooms_.push_back(room_of(p));
    note_room(rooms_.back());
    add_far(p, 1.0);
  }
  index_rooms();
}

void FarPairModel::index_rooms() const {
  const std::size_t n = moved_.size();
  cyl_start_.assign(n + 1, 0);
  for (const Room& r : rooms_) ++cyl_start_[r.a + 1], ++cyl_start_[r.b + 1];
  for (std::size_t c = 0; c < n; ++c) cyl_start_[c + 1] += cyl_start_[c];
  cyl_pairs_.resize(cyl_start_[n]);
  cyl_room_min_.assign(n, std::numeric_limits<double>::infinity());
  cyl_offsets_max_.assign(n, 0.0);
  std::vector<std::uint32_t> next(cyl_start_.begin(), cyl_start_.end() - 1);
  for (std::size_t k = 0; k < rooms_.size(); ++k) {
    const Room& r = rooms_[k];
    const double room = 1.0 / r.inv_room, offsets = r.off_a + r.off_b;
    for (const std::uint32_t c : {r.a, r.b}) {
      cyl_pairs_[next[c]++] = static_cast<std::uint32_t>(k);
      cyl_room_min_[c] = std::min(cyl_room_min_[c], room);
      cyl_offsets_max_[c] = std::max(cyl_offsets_max_[c], offsets);
    }
  }
}

void FarPairModel::index_cylinder(std::uint32_t c) const {
  double room_min = std::numeric_limits<double>::infinity(), offsets_max = 0.0;
  for (std::uint32_t q = cyl_start_[c]; q < cyl_start_[c + 1]; ++q) {
    const Room& r = rooms_[cyl_pairs_[q]];
    room_min = std::min(room_min, 1.0 / r.inv_room);
    offsets_max = std::max(offsets_max, r.off_a + r.off_b);
  }
  cyl_room_min_[c] = room_min;
  cyl_offsets_max_[c] = offsets_max;
}

void FarPairModel::store(PairMemo& memo) {
  if (!modelled_) stored_ = true;  // (a built model keeps what it needs in far_ and near_)
  memo.replace(std::move(built_));
  built_.clear();
}

void FarPairModel::locate(std::span<const double> x, std::size_t e, FarPair& p) const {
  p.element = e;
  p.beads = ev_->element_beads(e).index;
  p.y = PairMemo::coords_of(x, p.beads);
}

double FarPairModel::evaluate(std::span<const double> x, std::size_t e, const std::array<std::uint32_t, 4>& beads,
                              std::array<double, 12>& g) {
  // The scratch array is zero outside this call; the four beads are distinct (the pair's
  // cylinders share no bead).
  const double u = ev_->add_element_forces(x, e, scratch_);
  for (std::size_t k = 0; k < 4; ++k)
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t i = 3 * beads[k] + c;
      g[3 * k + c] = -scratch_[i];
      scratch_[i] = 0.0;
    }
  return u;
}

double FarPairModel::pair_distance(const PairMemo::Coords& y) {
  const Vec3 ri{y[0], y[1], y[2]}, rj{y[6], y[7], y[8]};
  return segment_distance(ri, Vec3{y[3], y[4], y[5]} - ri, rj, Vec3{y[9], y[10], y[11]} - rj);
}

void FarPairModel::finish(FarPair& p, double u, double d) const {
  double shift = 0.0;
  for (std::size_t k = 0; k < 4; ++k) {
    double off2 = 0.0;
    for (std::size_t c = 0; c < 3; ++c) {
      const double dx = x0_[3 * p.beads[k] + c] - p.y[3 * k + c];
      shift += p.g[3 * k + c] * dx;
      off2 += dx * dx;
    }
    p.offset[k] = std::sqrt(off2);
  }
  p.c = u + shift;
  p.inv_room = 1.0 / (d - min_distance_);
}

void FarPairModel::add_far(const FarPair& p, double sign) const {
  for (std::size_t k = 0; k < 4; ++k)
    for (std::size_t c = 0; c < 3; ++c) g_far_[3 * p.beads[k] + c] += sign * p.g[3 * k + c];
  c_far_ += sign * p.c;
}

double FarPairModel::exact_part(std::span<const double> x, std::span<double> f) const {
  double u = 0.0;
  for (const auto& t : ff_->terms())
    if (t.get() != ev_) u += t->add_forces(x, f);
  for (std::size_t e : near_) u += ev_->add_element_forces(x, e, f);
  return u;
}

double FarPairModel::measure_moves(std::span<const double> x) const {
  const std::size_t n = moved_.size();
  double largest = 0.0;
  for (std::size_t b = 0; b < n; ++b) {
    moved_[b] = norm(bead(x, b) - bead(x0_, b));
    largest = std::max(largest, moved_[b]);
  }
  for (std::size_t b = 0; b + 1 < n; ++b) moved_[b] = std::max(moved_[b], moved_[b + 1]);
  return largest;
}

double FarPairModel::pair_use(std::span<const double> x, const FarPair& p) const {
  double m[4];
  for (std::size_t k = 0; k < 4; ++k)
    m[k] = norm(bead(x, p.beads[k]) - Vec3{p.y[3 * k], p.y[3 * k + 1], p.y[3 * k + 2]});
  return (std::max(m[0], m[1]) + std::max(m[2], m[3])) * p.inv_room;
}

double FarPairModel::margin_used(std::span<const double> x) const {
  build_model();
  measure_moves(x);
  double used = 0.0;
  // The exact use only where the cheap bound could raise the maximum.
  for (std::size_t k = 0; k < rooms_.size(); ++k)
    if (pair_use_bound(rooms_[k]) > used) used = std::max(used, pair_use(x, far_[k]));
  return used;
}

bool FarPairModel::room_exceeded(std::span<const double> x, double fraction) const {
  build_model();
  const double largest = measure_moves(x);
  // Every pair's use is at most (2 largest + its offsets) * its inverse room; the factor
  // covers the rounding of that bound against each pair's own (summed in another order).
  constexpr double kRounding = 1.0 + 1e-12;
  if ((2.0 * largest + max_offsets_) * max_inv_room_ * kRounding <= fraction) return false;
  // The pairs of the cylinders that moved beyond their cold bound (a pair of two such
  // cylinders is looked at twice, which costs less than telling whether it was).
  for (std::size_t c = 0; c + 1 < cyl_start_.size(); ++c) {
    if (cyl_start_[c] == cyl_start_[c + 1] || !(moved_[c] > cold_below(c, fraction))) continue;
    for (std::uint32_t q = cyl_start_[c]; q < cyl_start_[c + 1]; ++q) {
      const std::uint32_t k = cyl_pairs_[q];
      if (pair_use_bound(rooms_[k]) > fraction && pair_use(x, far_[k]) > fraction) return true;
    }
  }
  return false;
}

std::size_t FarPairModel::relinearize(std::span<const double> x, double fraction, double* value,
                                      std::span<double> grad) {
  if (value != nullptr && grad.size() != x0_.size())
    throw std::invalid_argument("FarPairModel::relinearize: the gradient has the wrong size");
  build_model();
  std::size_t count = 0, kept = 0;
  bool dropped = false;
  touched_.clear();
  // The bound from the cylinders' moves first (pair_use <= pair_use_bound; the factor covers
  // their rounding), the exact use only where it could pass the fraction.
  constexpr double kRounding = 1.0 + 1e-12;
  measure_moves(x);
  for (std::size_t k = 0; k < far_.size(); ++k) {
    FarPair& p = far_[k];
    if (pair_use_bound(rooms_[k]) * kRounding > fraction && pair_use(x, p) > fraction) {
      add_far(p, -1.0);
      // The pair's old linear share at x, to be replaced by its exact value there (which the
      // new linearisation, or the exact set, gives at x).
      double old_share = p.c;
      if (value != nullptr)
        for (std::size_t b = 0; b < 4; ++b)
          for (std::size_t c = 0; c < 3; ++c) old_share += p.g[3 * b + c] * (x[3 * p.beads[b] + c] - x0_[3 * p.beads[b] + c]);
      const std::array<double, 12> old_g = p.g;
      locate(x, p.element, p);
      const double u = evaluate(x, p.element, p.beads, p.g);
      if (value != nullptr) {
        *value += u - old_share;
        for (std::size_t b = 0; b < 4; ++b)
          for (std::size_t c = 0; c < 3; ++c) grad[3 * p.beads[b] + c] += p.g[3 * b + c] - old_g[3 * b + c];
      }
      const double d = pair_distance(p.y);
      finish(p, u, d);
      ++count;
      if (d < far_distance_ || !std::isfinite(p.c)) {
        near_.push_back(p.element);
        dropped = true;
        continue;
      }
      add_far(p, 1.0);
      rooms_[k] = room_of(p);
      note_room(rooms_[k]);
      touched_.push_back(rooms_[k].a);
      touched_.push_back(rooms_[k].b);
    }
    if (kept != k) {
      rooms_[kept] = rooms_[k];
      far_[kept] = p;
    }
    ++kept;
  }
  far_.resize(kept);
  rooms_.resize(kept);
  if (dropped) {
    index_rooms();
  } else {
    // Same pairs at the same places: only the bounds of the cylinders whose pairs changed.
    for (const std::uint32_t c : touched_) index_cylinder(c);
  }
  return count;
}

double FarPairModel::operator()(std::span<const double> x, std::span<double> grad) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (room_exceeded(x, 1.0)) return kInf;  // (builds the model)
  std::fill(grad.begin(), grad.end(), 0.0);
  const double un = exact_part(x, grad);
  if (!std::isfinite(un)) return kInf;
  double lin = c_far_;
  for (std::size_t i = 0; i < grad.size(); ++i) {
    lin += g_far_[i] * (x[i] - x0_[i]);
    grad[i] = g_far_[i] - grad[i];
    if (!std::isfinite(grad[i])) return kInf;
  }
  return un + lin;
}

}  // namespace cytoquake::sim

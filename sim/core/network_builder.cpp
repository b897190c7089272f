#include "sim/core/network_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "sim/core/segment_distance.hpp"

namespace cytoquake::sim {

namespace {

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    const double l = norm(v);
    if (l > 1e-12) return (1.0 / l) * v;
  }
}

// Rotates direction u by angle theta about a random axis perpendicular to it.
Vec3 deflect(const Vec3& u, double theta, std::mt19937_64& rng) {
  Vec3 w = cross(u, random_unit(rng));
  while (norm(w) < 1e-6) w = cross(u, random_unit(rng));
  w = (1.0 / norm(w)) * w;
  return std::cos(theta) * u + std::sin(theta) * w;
}

// Uniform grid of points over the box for the neighbour queries of the builder (O(1) per
// query instead of a scan over everything placed so far).
class PointGrid {
 public:
  PointGrid(const std::array<double, 3>& box, double cell) : cell_(cell) {
    for (int d = 0; d < 3; ++d) n_[d] = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(box[d] / cell)));
    cells_.resize(n_[0] * n_[1] * n_[2]);
  }
  void insert(std::size_t index, const Vec3& p) { cells_[flat(p)].push_back(index); }
  /// Calls fn(index) for every point in the cells within `radius` of p (a superset of the
  /// points within radius).
  template <class Fn>
  void near(const Vec3& p, double radius, Fn fn) const {
    std::size_t lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      lo[d] = coord(p[d] - radius, d);
      hi[d] = coord(p[d] + radius, d);
    }
    for (std::size_t a = lo[0]; a <= hi[0]; ++a)
      for (std::size_t b = lo[1]; b <= hi[1]; ++b)
        for (std::size_t c = lo[2]; c <= hi[2]; ++c)
          for (std::size_t i : cells_[(a * n_[1] + b) * n_[2] + c]) fn(i);
  }

 private:
  std::size_t coord(double v, int d) const {
    if (!(v > 0.0)) return 0;
    return std::min(static_cast<std::size_t>(v / cell_), n_[d] - 1);
  }
  std::size_t flat(const Vec3& p) const { return (coord(p.x, 0) * n_[1] + coord(p.y, 1)) * n_[2] + coord(p.z, 2); }
  double cell_;
  std::size_t n_[3];
  std::vector<std::vector<std::size_t>> cells_;
};

struct Site {
  std::size_t filament, cylinder;
  double position;
  Vec3 r;
};

std::vector<Site> sites(const Network& net, std::int64_t per_cylinder) {
  std::vector<Site> out;
  for (std::size_t f = 0; f < net.filaments.size(); ++f)
    for (std::size_t c = 0; c < net.filaments[f].num_cylinders(); ++c)
      for (std::int64_t k = 0; k < per_cylinder; ++k) {
        const BindingSite s{f, c, (static_cast<double>(k) + 0.5) / static_cast<double>(per_cylinder)};
        out.push_back({f, c, s.position, site_position(net, s)});
      }
  return out;
}

// Picks `count` pairs of free sites on different filaments with distance in [dmin, dmax].
template <class Add>
void bind_pairs(const Network& net, std::int64_t per_cylinder, std::size_t count, double dmin, double dmax,
                std::size_t max_attempts, std::mt19937_64& rng, const char* what, Add add) {
  if (count == 0) return;
  const auto s = sites(net, per_cylinder);
  PointGrid grid(net.box, dmax);
  for (std::size_t k = 0; k < s.size(); ++k) grid.insert(k, s[k].r);
  std::vector<char> used(s.size(), 0);
  std::uniform_int_distribution<std::size_t> pick(0, s.size() - 1);
  std::vector<std::size_t> cand;
  std::size_t placed = 0, attempts = 0;
  while (placed < count) {
    if (++attempts > max_attempts)
      throw std::runtime_error(std::string("random_network: could not place ") + std::to_string(count) + " " + what +
                               " (placed " + std::to_string(placed) + ")");
    const std::size_t i = pick(rng);
    if (used[i]) continue;
    cand.clear();
    grid.near(s[i].r, dmax, [&](std::size_t j) {
      if (used[j] || s[j].filament == s[i].filament) return;
      const double d = norm(s[j].r - s[i].r);
      if (d >= dmin && d <= dmax) cand.push_back(j);
    });
    std::sort(cand.begin(), cand.end());  // the draw below must not depend on the grid's order
    if (cand.empty()) continue;
    const std::size_t j = cand[std::uniform_int_distribution<std::size_t>(0, cand.size() - 1)(rng)];
    used[i] = used[j] = 1;
    add(BindingSite{s[i].filament, s[i].cylinder, s[i].position},
        BindingSite{s[j].filament, s[j].cylinder, s[j].position}, norm(s[j].r - s[i].r));
    ++placed;
  }
}

}  // namespace

Network random_network(const RandomNetworkSpec& spec, const MechanicsParams& params, std::mt19937_64& rng) {
  params.validate();
  const MechanicsDerived derived(params);
  const double lc = derived.full_cylinder_length;
  Network net;
  net.box = spec.box;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> hinge(0.0, spec.hinge_angle_sd);

  struct Seg {
    Vec3 p, a;
    std::size_t filament;
  };
  std::vector<Seg> placed;
  // Two cylinders closer than min_separation have midpoints within lc + min_separation.
  const double reach = lc + spec.min_separation;
  PointGrid grid(spec.box, reach);
  std::size_t attempts = 0;
  while (net.filaments.size() < spec.filaments) {
    if (++attempts > spec.max_attempts)
      throw std::runtime_error("random_network: could not place " + std::to_string(spec.filaments) +
                               " filaments without overlap (placed " + std::to_string(net.filaments.size()) + ")");
    Filament fil;
    Vec3 p;
    for (int d = 0; d < 3; ++d) p[d] = spec.wall_margin + uni(rng) * (spec.box[d] - 2.0 * spec.wall_margin);
    Vec3 u = random_unit(rng);
    fil.beads.push_back(p);
    bool ok = true;
    std::vector<Seg> mine;
    for (std::size_t c = 0; c < spec.cylinders_per_filament && ok; ++c) {
      if (c > 0) u = deflect(u, hinge(rng), rng);
      const Vec3 q = p + lc * u;
      for (int d = 0; d < 3; ++d)
        if (q[d] < spec.wall_margin || q[d] > spec.box[d] - spec.wall_margin) ok = false;
      if (ok)
        grid.near(0.5 * (p + q), reach, [&](std::size_t k) {
          if (ok && segment_distance(p, q - p, placed[k].p, placed[k].a) < spec.min_separation) ok = false;
        });
      mine.push_back({p, q - p, net.filaments.size()});
      fil.beads.push_back(q);
      fil.cylinder_monomers.push_back(params.cylinder_monomers);
      p = q;
    }
    if (!ok) continue;
    for (const auto& m : mine) {
      grid.insert(placed.size(), m.p + 0.5 * m.a);
      placed.push_back(m);
    }
    net.filaments.push_back(std::move(fil));
  }

  bind_pairs(net, spec.linker_sites_per_cylinder, spec.linkers, spec.linker_min_distance, spec.linker_max_distance,
             spec.max_attempts, rng, "linkers", [&](const BindingSite& a, const BindingSite& b, double l) {
               net.linkers.push_back({a, b, l});
             });
  std::uniform_int_distribution<std::int64_t> heads(spec.motor_heads_min, spec.motor_heads_max);
  bind_pairs(net, spec.motor_sites_per_cylinder, spec.motors, spec.motor_min_distance, spec.motor_max_distance,
             spec.max_attempts, rng, "motors", [&](const BindingSite& a, const BindingSite& b, double l) {
               const std::int64_t n = heads(rng);
               net.motors.push_back({a, b, l, n, spec.motor_duty_ratio * static_cast<double>(n)});
             });
  net.assign_bead_ids();
  net.validate(params);
  return net;
}

}  // namespace cytoquake::sim

#include "stability/hessian.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace cytoquake::stability {

std::string_view to_string(HessianMethod m) { return m == HessianMethod::Colored ? "colored" : "naive"; }

HessianMethod hessian_method_from_string(std::string_view s) {
  if (s == "colored") return HessianMethod::Colored;
  if (s == "naive") return HessianMethod::Naive;
  throw std::invalid_argument("unknown Hessian method '" + std::string(s) + "' (valid: colored, naive)");
}

double BlockHessian::at(std::size_t r, std::size_t c) const {
  const std::size_t i = r / 3, j = c / 3;
  const auto first = col.begin() + static_cast<std::ptrdiff_t>(row_start[i]);
  const auto last = col.begin() + static_cast<std::ptrdiff_t>(row_start[i + 1]);
  const auto it = std::lower_bound(first, last, static_cast<std::uint32_t>(j));
  if (it == last || *it != j) return 0.0;
  return blocks[9 * static_cast<std::size_t>(it - col.begin()) + 3 * (r % 3) + (c % 3)];
}

void BlockHessian::multiply(std::span<const double> v, std::span<double> y) const {
  for (std::size_t i = 0; i < num_beads; ++i) {
    double s[3] = {0.0, 0.0, 0.0};
    for (std::size_t k = row_start[i]; k < row_start[i + 1]; ++k) {
      const double* b = &blocks[9 * k];
      const double* vj = &v[3 * col[k]];
      for (int mu = 0; mu < 3; ++mu) s[mu] += b[3 * mu] * vj[0] + b[3 * mu + 1] * vj[1] + b[3 * mu + 2] * vj[2];
    }
    y[3 * i] = s[0];
    y[3 * i + 1] = s[1];
    y[3 * i + 2] = s[2];
  }
}

namespace {

constexpr int kPowerIterations = 60;
constexpr std::uint64_t kPowerIterationSeed = 20261214;

struct Incidence {
  std::uint32_t term, element;
};

// Bead interaction graph: beads are adjacent when some element couples both.
struct Graph {
  std::vector<std::vector<std::uint32_t>> nbr;  // sorted, includes the bead itself
  std::vector<std::vector<Incidence>> inc;      // elements that touch each bead
};

Graph build_graph(const sim::ForceField& ff) {
  const std::size_t n = ff.num_beads();
  Graph g;
  g.nbr.resize(n);
  g.inc.resize(n);
  const auto terms = ff.terms();
  for (std::uint32_t t = 0; t < terms.size(); ++t) {
    const sim::ForceTerm& term = *terms[t];
    for (std::size_t e = 0; e < term.num_elements(); ++e) {
      const sim::ElementBeads eb = term.element_beads(e);
      const auto beads = eb.beads();
      for (std::size_t a = 0; a < beads.size(); ++a) {
        g.inc[beads[a]].push_back({t, static_cast<std::uint32_t>(e)});
        for (std::size_t b = 0; b < beads.size(); ++b) g.nbr[beads[a]].push_back(beads[b]);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    auto& v = g.nbr[i];
    v.push_back(static_cast<std::uint32_t>(i));
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    auto& w = g.inc[i];
    std::sort(w.begin(), w.end(), [](const Incidence& a, const Incidence& b) {
      return a.term != b.term ? a.term < b.term : a.element < b.element;
    });
    w.erase(
        std::unique(w.begin(), w.end(),
                    [](const Incidence& a, const Incidence& b) { return a.term == b.term && a.element == b.element; }),
        w.end());
  }
  return g;
}

BlockHessian empty_pattern(const Graph& g) {
  BlockHessian h;
  h.num_beads = g.nbr.size();
  h.row_start.assign(h.num_beads + 1, 0);
  for (std::size_t i = 0; i < h.num_beads; ++i) h.row_start[i + 1] = h.row_start[i] + g.nbr[i].size();
  h.col.reserve(h.row_start.back());
  for (const auto& v : g.nbr) h.col.insert(h.col.end(), v.begin(), v.end());
  h.blocks.assign(9 * h.col.size(), 0.0);
  return h;
}

std::size_t block_index(const BlockHessian& h, std::size_t i, std::size_t j) {
  const auto first = h.col.begin() + static_cast<std::ptrdiff_t>(h.row_start[i]);
  const auto last = h.col.begin() + static_cast<std::ptrdiff_t>(h.row_start[i + 1]);
  const auto it = std::lower_bound(first, last, static_cast<std::uint32_t>(j));
  return static_cast<std::size_t>(it - h.col.begin());
}

// Greedy distance-2 colouring in bead order.
std::vector<std::uint32_t> distance2_coloring(const Graph& g, std::size_t& ncolors) {
  const std::size_t n = g.nbr.size();
  constexpr std::uint32_t kNone = ~0u;
  std::vector<std::uint32_t> color(n, kNone);
  std::vector<std::size_t> stamp;  // stamp[c] == v + 1: colour c is forbidden for v
  ncolors = 0;
  for (std::size_t v = 0; v < n; ++v) {
    for (auto u : g.nbr[v])
      for (auto w : g.nbr[u])
        if (color[w] != kNone) {
          if (stamp.size() <= color[w]) stamp.resize(color[w] + 1, 0);
          stamp[color[w]] = v + 1;
        }
    std::uint32_t c = 0;
    while (c < stamp.size() && stamp[c] == v + 1) ++c;
    color[v] = c;
    ncolors = std::max<std::size_t>(ncolors, c + 1);
  }
  return color;
}

void assemble_colored(sim::ForceField& ff, std::span<const double> x, double h, const Graph& g, BlockHessian& H) {
  const std::size_t n = g.nbr.size();
  std::size_t ncolors = 0;
  const auto color = distance2_coloring(g, ncolors);
  H.colors = ncolors;
  std::vector<std::vector<std::uint32_t>> members(ncolors);
  for (std::size_t i = 0; i < n; ++i) members[color[i]].push_back(static_cast<std::uint32_t>(i));

  const auto terms = ff.terms();
  std::vector<std::vector<std::size_t>> seen(terms.size());
  for (std::size_t t = 0; t < terms.size(); ++t) seen[t].assign(terms[t]->num_elements(), 0);
  std::vector<double> xd(x.begin(), x.end()), fp(x.size(), 0.0), fm(x.size(), 0.0), den(n, 0.0);
  std::vector<Incidence> elems;
  std::vector<std::uint32_t> touched;
  std::vector<std::size_t> touched_stamp(n, 0);

  for (std::size_t c = 0; c < ncolors; ++c) {
    // Elements touching any bead of this colour, each once.
    elems.clear();
    touched.clear();
    for (auto j : members[c])
      for (const Incidence& in : g.inc[j])
        if (seen[in.term][in.element] != c + 1) {
          seen[in.term][in.element] = c + 1;
          elems.push_back(in);
          const sim::ElementBeads eb = terms[in.term]->element_beads(in.element);
          for (auto b : eb.beads())
            if (touched_stamp[b] != c + 1) {
              touched_stamp[b] = c + 1;
              touched.push_back(b);
            }
        }
    auto evaluate = [&](std::vector<double>& f) {
      for (const Incidence& in : elems) terms[in.term]->add_element_forces(xd, in.element, f);
      H.force_evaluations += elems.size();
    };
    for (int nu = 0; nu < 3; ++nu) {
      for (auto j : members[c]) xd[3 * j + nu] = x[3 * j + nu] + h;
      evaluate(fp);
      for (auto j : members[c]) {
        const double xp = xd[3 * j + nu];
        xd[3 * j + nu] = x[3 * j + nu] - h;
        den[j] = xp - xd[3 * j + nu];  // the step actually taken in floating point
      }
      evaluate(fm);
      for (auto j : members[c]) {
        xd[3 * j + nu] = x[3 * j + nu];
        for (auto i : g.nbr[j]) {
          double* b = &H.blocks[9 * block_index(H, i, j)];
          for (int mu = 0; mu < 3; ++mu) b[3 * mu + nu] = -(fp[3 * i + mu] - fm[3 * i + mu]) / den[j];
        }
      }
      for (auto b : touched)
        for (int mu = 0; mu < 3; ++mu) fp[3 * b + mu] = fm[3 * b + mu] = 0.0;
    }
  }
}

void assemble_naive(sim::ForceField& ff, std::span<const double> x, double h, const Graph& g, BlockHessian& H) {
  const std::size_t n = g.nbr.size();
  const auto terms = ff.terms();
  std::vector<double> xd(x.begin(), x.end()), fp(x.size()), fm(x.size());
  std::vector<char> in_pattern(n, 0);
  auto full_forces = [&](std::vector<double>& f) {
    std::fill(f.begin(), f.end(), 0.0);
    for (const auto& t : terms) t->add_forces(xd, f);
    ++H.force_evaluations;
  };
  for (std::size_t j = 0; j < n; ++j) {
    for (auto i : g.nbr[j]) in_pattern[i] = 1;
    for (int nu = 0; nu < 3; ++nu) {
      const std::size_t k = 3 * j + nu;
      xd[k] = x[k] + h;
      full_forces(fp);
      const double xp = xd[k];
      xd[k] = x[k] - h;
      const double d = xp - xd[k];
      full_forces(fm);
      xd[k] = x[k];
      for (std::size_t i = 0; i < n; ++i)
        for (int mu = 0; mu < 3; ++mu) {
          const double v = -(fp[3 * i + mu] - fm[3 * i + mu]) / d;
          if (in_pattern[i])
            H.blocks[9 * block_index(H, i, j) + 3 * mu + nu] = v;
          else
            H.outside_pattern = std::max(H.outside_pattern, std::abs(v));
        }
    }
    for (auto i : g.nbr[j]) in_pattern[i] = 0;
  }
}

// ||A||_2 for the antisymmetric part A = (H - H^T)/2 of the raw matrix, by power iteration
// on A^T A = -A^2 from a fixed start vector (deterministic).
double antisymmetric_norm(const BlockHessian& H) {
  BlockHessian A = H;
  for (std::size_t i = 0; i < H.num_beads; ++i)
    for (std::size_t k = H.row_start[i]; k < H.row_start[i + 1]; ++k) {
      const double* b = &H.blocks[9 * block_index(H, H.col[k], i)];
      for (int mu = 0; mu < 3; ++mu)
        for (int nu = 0; nu < 3; ++nu)
          A.blocks[9 * k + 3 * mu + nu] = 0.5 * (H.blocks[9 * k + 3 * mu + nu] - b[3 * nu + mu]);
    }
  const std::size_t n = H.dofs();
  std::vector<double> v(n), w(n), y(n);
  std::mt19937_64 rng(kPowerIterationSeed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (double& e : v) e = g(rng);
  double sigma = 0.0;
  for (int it = 0; it < kPowerIterations; ++it) {
    double nv = 0.0;
    for (double e : v) nv += e * e;
    nv = std::sqrt(nv);
    if (nv == 0.0) return 0.0;
    for (double& e : v) e /= nv;
    A.multiply(v, w);
    A.multiply(w, y);  // y = A^2 v = -(A^T A) v
    double s2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) s2 += w[i] * w[i];
    sigma = std::sqrt(s2);  // |A v| with |v| = 1: a lower bound that converges to ||A||_2
    for (std::size_t i = 0; i < n; ++i) v[i] = -y[i];
  }
  return sigma;
}

// H <- (H + H^T)/2 on the symmetric block pattern; returns ||H - H^T||_F / ||H||_F of the input.
void symmetrise(BlockHessian& H) {
  double diff2 = 0.0, norm2_raw = 0.0, norm2_sym = 0.0;
  for (std::size_t i = 0; i < H.num_beads; ++i)
    for (std::size_t k = H.row_start[i]; k < H.row_start[i + 1]; ++k) {
      const std::size_t j = H.col[k];
      if (j < i) continue;
      double* a = &H.blocks[9 * k];
      double* b = &H.blocks[9 * block_index(H, j, i)];  // block (j, i)
      for (int mu = 0; mu < 3; ++mu)
        for (int nu = 0; nu < 3; ++nu) {
          if (j == i && nu < mu) continue;
          double& hij = a[3 * mu + nu];
          double& hji = b[3 * nu + mu];
          const double mult = (j == i && mu == nu) ? 1.0 : 2.0;  // off-diagonal pairs count twice
          const double d = hij - hji;
          diff2 += mult * d * d;
          norm2_raw += (j == i && mu == nu) ? hij * hij : hij * hij + hji * hji;
          const double s = 0.5 * (hij + hji);
          hij = hji = s;
          norm2_sym += mult * s * s;
        }
    }
  H.asymmetry = norm2_raw > 0.0 ? std::sqrt(diff2 / norm2_raw) : 0.0;
  H.frobenius = std::sqrt(norm2_sym);
}

}  // namespace

BlockHessian assemble_hessian(sim::ForceField& ff, std::span<const double> x, const HessianOptions& opt) {
  if (ff.num_beads() == 0) throw std::invalid_argument("assemble_hessian: the network has no beads");
  if (!(std::isfinite(opt.step) && opt.step > 0.0))
    throw std::invalid_argument("assemble_hessian: step = " + std::to_string(opt.step) + " must be finite and > 0 nm");
  const auto t0 = std::chrono::steady_clock::now();
  ff.update(x);  // freeze the element sets (neighbour pairs) at x
  ff.energy(x);  // throws NonFiniteEnergy naming the element if x is not a valid configuration
  const Graph g = build_graph(ff);
  BlockHessian H = empty_pattern(g);
  if (opt.method == HessianMethod::Colored)
    assemble_colored(ff, x, opt.step, g, H);
  else
    assemble_naive(ff, x, opt.step, g, H);
  H.antisymmetric_norm = antisymmetric_norm(H);
  symmetrise(H);
  H.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return H;
}

std::vector<std::uint32_t> connected_components(const BlockHessian& h, std::size_t* count) {
  constexpr std::uint32_t kNone = ~0u;
  std::vector<std::uint32_t> comp(h.num_beads, kNone);
  std::vector<std::uint32_t> stack;
  std::uint32_t next = 0;
  for (std::size_t s = 0; s < h.num_beads; ++s) {
    if (comp[s] != kNone) continue;
    comp[s] = next;
    stack.assign(1, static_cast<std::uint32_t>(s));
    while (!stack.empty()) {
      const auto v = stack.back();
      stack.pop_back();
      for (std::size_t k = h.row_start[v]; k < h.row_start[v + 1]; ++k)
        if (comp[h.col[k]] == kNone) {
          comp[h.col[k]] = next;
          stack.push_back(h.col[k]);
        }
    }
    ++next;
  }
  if (count) *count = next;
  return comp;
}

}  // namespace cytoquake::stability

#include "sim/minimize/curvature_preconditioner.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/minimize/block_cholesky.hpp"
#include "sim/mechanics/force_field.hpp"

namespace cytoquake::sim {

struct CurvaturePreconditioner::Impl {
  const ForceField* ff;
  BlockCholesky own;
  BlockCholesky* chol = &own;  // or the caller's, kept between preconditioners
  // The 3 x 3 blocks the elements add, in assembly order: the beads they couple (needed once,
  // for the pattern), where they go in the factor's storage, and their values at the last
  // assembly.
  struct Block {
    std::uint32_t i, j;
    BlockCholesky::Slot slot;
  };
  std::vector<Block> blocks;
  std::vector<double> values;           // 9 per block, row-major
  std::vector<std::uint32_t> diagonal;  // slot index of each bead's diagonal block
  std::vector<double> h;
  // h sized for the first element of `term`.
  std::span<double> scratch_for(const ForceTerm& term) {
    const std::size_t dim = 3 * term.element_beads(0).count;
    h.resize(dim * dim);
    return h;
  }
  bool patterned = false;
  bool cross_links = true;

  // Evaluates every element curvature at x into `values` (and, on the first call, `blocks`):
  // per element, each unordered pair of distinct beads once (its transpose is implied) and
  // every block landing on the diagonal.
  void collect(std::span<const double> x) {
    const bool first = !patterned;
    std::size_t k = 0;
    // Rebuilds write the same number of blocks as the first build (checked below).
    if (first) {
      values.clear();
      // Room for one block per unordered bead pair of every element, diagonal included, as
      // each term's first element has beads (a hint: the vectors still grow if it is short).
      std::size_t bound = 0;
      for (const auto& term : ff->terms())
        if (term->num_elements() > 0 && term->element_curvature(x, 0, scratch_for(*term))) {
          const std::size_t c = term->element_beads(0).count;
          bound += term->num_elements() * c * (c + 1) / 2;
        }
      blocks.reserve(bound);
      values.reserve(9 * bound);
    }
    const auto filament = ff->bead_filaments();
    for (const auto& term : ff->terms()) {
      const std::size_t ne = term->num_elements();
      for (std::size_t e = 0; e < ne; ++e) {
        const ElementBeads eb = term->element_beads(e);
        const std::size_t dim = 3 * eb.count;
        h.resize(dim * dim);
        if (!term->element_curvature(x, e, h)) break;  // the term has none
        for (std::uint32_t p = 0; p < eb.count; ++p)
          for (std::uint32_t q = 0; q < eb.count; ++q) {
            if (eb.index[p] != eb.index[q] && p > q) continue;
            if (!cross_links && filament[eb.index[p]] != filament[eb.index[q]]) continue;
            if (first) {
              blocks.push_back({eb.index[p], eb.index[q], {}});
              values.resize(values.size() + 9);
            } else if (k >= blocks.size() || blocks[k].i != eb.index[p] || blocks[k].j != eb.index[q]) {
              throw std::logic_error("CurvaturePreconditioner: the element lists changed between builds");
            }
            double* out = &values[9 * k];
            const double* in = &h[3 * p * dim + 3 * q];
            for (std::size_t r = 0; r < 3; ++r)
              for (std::size_t c = 0; c < 3; ++c) out[3 * r + c] = in[r * dim + c];
            ++k;
          }
      }
    }
    if (k != blocks.size()) throw std::logic_error("CurvaturePreconditioner: the element lists changed between builds");
    patterned = true;
  }

  // The collected blocks, plus sigma on the diagonal, into the factor's storage.
  void scatter() {
    chol->clear_values();
    std::span<double> v = chol->values();
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const BlockCholesky::Slot s = blocks[b].slot;
      double* out = &v[9 * s.index];
      const double* in = &values[9 * b];
      for (std::size_t r = 0; r < 3; ++r)
        for (std::size_t c = 0; c < 3; ++c) out[s.transposed ? 3 * c + r : 3 * r + c] += in[3 * r + c];
    }
    for (const std::uint32_t s : diagonal) {
      v[9 * s] += kShift;
      v[9 * s + 4] += kShift;
      v[9 * s + 8] += kShift;
    }
  }
};

CurvaturePreconditioner::CurvaturePreconditioner(const ForceField& ff, std::span<const double> x,
                                                 std::int64_t refresh_every, bool cross_links, BlockCholesky* factor)
    : impl_(std::make_unique<Impl>()), refresh_every_(refresh_every) {
  if (refresh_every < 1)
    throw std::invalid_argument("CurvaturePreconditioner: refresh_every = " + std::to_string(refresh_every) +
                                " must be >= 1");
  Impl& d = *impl_;
  d.ff = &ff;
  d.cross_links = cross_links;
  if (factor != nullptr) d.chol = factor;
  d.collect(x);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (const auto& b : d.blocks)
    if (b.i != b.j) pairs.emplace_back(b.i, b.j);
  d.chol->analyze(ff.num_beads(), pairs);
  const auto slots = d.chol->pair_slots();
  std::size_t q = 0;
  for (auto& b : d.blocks) b.slot = b.i != b.j ? slots[q++] : d.chol->diagonal_slot(b.i);
  for (std::uint32_t b = 0; b < ff.num_beads(); ++b) d.diagonal.push_back(d.chol->diagonal_slot(b).index);
  d.scatter();
  d.chol->factorize();
  ++builds_;
}

CurvaturePreconditioner::~CurvaturePreconditioner() = default;
CurvaturePreconditioner::CurvaturePreconditioner(CurvaturePreconditioner&&) noexcept = default;
CurvaturePreconditioner& CurvaturePreconditioner::operator=(CurvaturePreconditioner&&) noexcept = default;

bool CurvaturePreconditioner::refresh(std::span<const double> x, std::int64_t iteration) {
  if (iteration % refresh_every_ != 0) return false;
  impl_->collect(x);
  impl_->scatter();
  impl_->chol->factorize();
  ++builds_;
  return true;
}

void CurvaturePreconditioner::apply(std::span<const double> g, std::span<double> z) const { impl_->chol->solve(g, z); }

}  // namespace cytoquake::sim

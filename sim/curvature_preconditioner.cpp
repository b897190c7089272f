#include "sim/curvature_preconditioner.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/block_cholesky.hpp"
#include "sim/force_field.hpp"

namespace cytoquake::sim {

struct CurvaturePreconditioner::Impl {
  const ForceField* ff;
  BlockCholesky chol;
  // The 3 x 3 blocks each element adds, in assembly order: where they go in the factor's
  // storage, and which block of the element's matrix they are.
  struct Add {
    BlockCholesky::Slot slot;
    std::uint8_t p, q;  // element-local beads
  };
  std::vector<Add> adds;
  std::vector<double> h;
};

namespace {

// Calls visit(term, e, eb) for every element of every term that has a curvature.
template <class Visit>
void for_each_curvature_element(const ForceField& ff, std::span<const double> x, std::vector<double>& h,
                                Visit&& visit) {
  for (const auto& term : ff.terms()) {
    const std::size_t ne = term->num_elements();
    for (std::size_t e = 0; e < ne; ++e) {
      const ElementBeads eb = term->element_beads(e);
      h.resize(9 * eb.count * eb.count);
      if (!term->element_curvature(x, e, h)) break;  // the term has none
      visit(eb);
    }
  }
}

// The element blocks (p, q) that go into A: each unordered pair of distinct beads once (its
// transpose is implied), and every block landing on the diagonal.
template <class Block>
void for_each_block(const ElementBeads& eb, Block&& block) {
  for (std::uint8_t p = 0; p < eb.count; ++p)
    for (std::uint8_t q = 0; q < eb.count; ++q)
      if (eb.index[p] == eb.index[q] || p < q) block(p, q);
}

}  // namespace

CurvaturePreconditioner::CurvaturePreconditioner(const ForceField& ff, std::span<const double> x,
                                                 std::int64_t refresh_every)
    : impl_(std::make_unique<Impl>()), refresh_every_(refresh_every) {
  if (refresh_every < 1)
    throw std::invalid_argument("CurvaturePreconditioner: refresh_every = " + std::to_string(refresh_every) +
                                " must be >= 1");
  Impl& d = *impl_;
  d.ff = &ff;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for_each_curvature_element(ff, x, d.h, [&](const ElementBeads& eb) {
    for_each_block(eb, [&](std::uint8_t p, std::uint8_t q) {
      if (eb.index[p] != eb.index[q]) pairs.emplace_back(eb.index[p], eb.index[q]);
    });
  });
  d.chol.analyze(ff.num_beads(), pairs);
  for_each_curvature_element(ff, x, d.h, [&](const ElementBeads& eb) {
    for_each_block(eb, [&](std::uint8_t p, std::uint8_t q) {
      d.adds.push_back({d.chol.slot(eb.index[p], eb.index[q]), p, q});
    });
  });
  assemble(x);
  d.chol.factorize();
  ++builds_;
}

CurvaturePreconditioner::~CurvaturePreconditioner() = default;
CurvaturePreconditioner::CurvaturePreconditioner(CurvaturePreconditioner&&) noexcept = default;
CurvaturePreconditioner& CurvaturePreconditioner::operator=(CurvaturePreconditioner&&) noexcept = default;

void CurvaturePreconditioner::assemble(std::span<const double> x) {
  Impl& d = *impl_;
  d.chol.clear_values();
  std::span<double> v = d.chol.values();
  std::size_t next = 0;
  for_each_curvature_element(*d.ff, x, d.h, [&](const ElementBeads& eb) {
    const std::size_t dim = 3 * eb.count;
    for_each_block(eb, [&](std::uint8_t p, std::uint8_t q) {
      if (next >= d.adds.size() || d.adds[next].p != p || d.adds[next].q != q)
        throw std::logic_error("CurvaturePreconditioner: the element lists changed between builds");
      const BlockCholesky::Slot s = d.adds[next++].slot;
      double* out = &v[9 * s.index];
      for (std::size_t r = 0; r < 3; ++r)
        for (std::size_t c = 0; c < 3; ++c)
          out[s.transposed ? 3 * c + r : 3 * r + c] += d.h[(3 * p + r) * dim + 3 * q + c];
    });
  });
  if (next != d.adds.size()) throw std::logic_error("CurvaturePreconditioner: the element lists changed between builds");
  for (std::uint32_t b = 0; b < d.ff->num_beads(); ++b) {
    double* out = &v[9 * d.chol.slot(b, b).index];
    out[0] += kShift;
    out[4] += kShift;
    out[8] += kShift;
  }
}

bool CurvaturePreconditioner::refresh(std::span<const double> x, std::int64_t iteration) {
  if (iteration % refresh_every_ != 0) return false;
  assemble(x);
  impl_->chol.factorize();
  ++builds_;
  return true;
}

void CurvaturePreconditioner::apply(std::span<const double> g, std::span<double> z) const { impl_->chol.solve(g, z); }

}  // namespace cytoquake::sim

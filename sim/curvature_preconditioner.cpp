#include "sim/curvature_preconditioner.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/force_field.hpp"

namespace cytoquake::sim {

struct CurvaturePreconditioner::Impl {
  const ForceField* ff;
  std::vector<Eigen::Triplet<double>> triplets;  // lower triangle, in assembly order
  std::vector<int> slot;                         // triplet k -> its entry in m.valuePtr()
  std::vector<double> h;
  Eigen::SparseMatrix<double> m;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
};

CurvaturePreconditioner::CurvaturePreconditioner(const ForceField& ff, std::span<const double> x,
                                                 std::int64_t refresh_every)
    : impl_(std::make_unique<Impl>()), refresh_every_(refresh_every) {
  if (refresh_every < 1)
    throw std::invalid_argument("CurvaturePreconditioner: refresh_every = " + std::to_string(refresh_every) +
                                " must be >= 1");
  impl_->ff = &ff;
  const auto n = static_cast<Eigen::Index>(ff.num_dofs());
  impl_->m.resize(n, n);
  assemble(x);
  impl_->ldlt.analyzePattern(impl_->m);
  impl_->ldlt.factorize(impl_->m);
  if (impl_->ldlt.info() != Eigen::Success) throw std::runtime_error("CurvaturePreconditioner: factorisation failed");
  ++builds_;
}

CurvaturePreconditioner::~CurvaturePreconditioner() = default;
CurvaturePreconditioner::CurvaturePreconditioner(CurvaturePreconditioner&&) noexcept = default;
CurvaturePreconditioner& CurvaturePreconditioner::operator=(CurvaturePreconditioner&&) noexcept = default;

void CurvaturePreconditioner::assemble(std::span<const double> x) {
  Impl& d = *impl_;
  const bool first = d.slot.empty();
  d.triplets.clear();
  const std::size_t n = d.ff->num_dofs();
  std::uint32_t dof[12];
  for (const auto& term : d.ff->terms()) {
    const std::size_t ne = term->num_elements();
    for (std::size_t e = 0; e < ne; ++e) {
      const ElementBeads eb = term->element_beads(e);
      const std::size_t k = 3 * eb.count;
      d.h.resize(k * k);
      if (!term->element_curvature(x, e, d.h)) break;  // the term has none
      for (std::uint32_t b = 0; b < eb.count; ++b)
        for (std::uint32_t c = 0; c < 3; ++c) dof[3 * b + c] = 3 * eb.index[b] + c;
      // Entries of the lower triangle only (the factorisation reads no other); explicit
      // zeros are kept so that the pattern, and the symbolic factorisation, stay the same.
      for (std::size_t i = 0; i < k; ++i)
        for (std::size_t j = 0; j < k; ++j)
          if (dof[i] >= dof[j])
            d.triplets.emplace_back(static_cast<int>(dof[i]), static_cast<int>(dof[j]), d.h[i * k + j]);
    }
  }
  for (std::size_t i = 0; i < n; ++i) d.triplets.emplace_back(static_cast<int>(i), static_cast<int>(i), kShift);
  if (first) {
    // The pattern once; later assemblies add into the stored entries in the same order
    // (the order setFromTriplets sums duplicates in, so the values are the same).
    d.m.setFromTriplets(d.triplets.begin(), d.triplets.end());
    d.slot.reserve(d.triplets.size());
    const int* outer = d.m.outerIndexPtr();
    const int* inner = d.m.innerIndexPtr();
    for (const auto& t : d.triplets) {
      const int* lo = inner + outer[t.col()];
      const int* hi = inner + outer[t.col() + 1];
      d.slot.push_back(static_cast<int>(std::lower_bound(lo, hi, t.row()) - inner));
    }
    return;
  }
  if (d.triplets.size() != d.slot.size())
    throw std::logic_error("CurvaturePreconditioner: the element lists changed between builds");
  double* v = d.m.valuePtr();
  std::fill(v, v + d.m.nonZeros(), 0.0);
  for (std::size_t t = 0; t < d.triplets.size(); ++t) v[d.slot[t]] += d.triplets[t].value();
}

bool CurvaturePreconditioner::refresh(std::span<const double> x, std::int64_t iteration) {
  if (iteration % refresh_every_ != 0) return false;
  assemble(x);
  impl_->ldlt.factorize(impl_->m);
  if (impl_->ldlt.info() != Eigen::Success) throw std::runtime_error("CurvaturePreconditioner: factorisation failed");
  ++builds_;
  return true;
}

void CurvaturePreconditioner::apply(std::span<const double> g, std::span<double> z) const {
  const Eigen::Map<const Eigen::VectorXd> gv(g.data(), static_cast<Eigen::Index>(g.size()));
  Eigen::Map<Eigen::VectorXd> zv(z.data(), static_cast<Eigen::Index>(z.size()));
  zv = impl_->ldlt.solve(gv);
}

}  // namespace cytoquake::sim

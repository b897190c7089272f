#include "sim/minimize/block_cholesky.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace cytoquake::sim {

namespace {

// 3 x 3 blocks, row-major.
using B3 = double[9];

// c = a b
inline void mul(const double* a, const double* b, double* c) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}
// c -= a b
inline void sub_mul(const double* a, const double* b, double* c) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c[3 * i + j] -= a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}
// c -= a^T a
inline void sub_ata(const double* a, double* c) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c[3 * i + j] -= a[i] * a[j] + a[3 + i] * a[3 + j] + a[6 + i] * a[6 + j];
}
// y = a v, y -= a v, y = a^T v, y -= a^T v for 3-vectors
inline void mulv(const double* a, const double* v, double* y) {
  for (int i = 0; i < 3; ++i) y[i] = a[3 * i] * v[0] + a[3 * i + 1] * v[1] + a[3 * i + 2] * v[2];
}
inline void sub_mulv(const double* a, const double* v, double* y) {
  for (int i = 0; i < 3; ++i) y[i] -= a[3 * i] * v[0] + a[3 * i + 1] * v[1] + a[3 * i + 2] * v[2];
}
inline void mulv_t(const double* a, const double* v, double* y) {
  for (int i = 0; i < 3; ++i) y[i] = a[i] * v[0] + a[3 + i] * v[1] + a[6 + i] * v[2];
}
inline void sub_mulv_t(const double* a, const double* v, double* y) {
  for (int i = 0; i < 3; ++i) y[i] -= a[i] * v[0] + a[3 + i] * v[1] + a[6 + i] * v[2];
}

// Lower-triangular l with l l^T = d (the lower triangle of d is read); false unless d is
// positive definite.
bool chol3(const double* d, double* l) {
  std::fill(l, l + 9, 0.0);
  const double l00 = d[0];
  if (!(l00 > 0.0)) return false;
  l[0] = std::sqrt(l00);
  l[3] = d[3] / l[0];
  l[6] = d[6] / l[0];
  const double l11 = d[4] - l[3] * l[3];
  if (!(l11 > 0.0)) return false;
  l[4] = std::sqrt(l11);
  l[7] = (d[7] - l[6] * l[3]) / l[4];
  const double l22 = d[8] - l[6] * l[6] - l[7] * l[7];
  if (!(l22 > 0.0)) return false;
  l[8] = std::sqrt(l22);
  return true;
}

// Inverse of a lower-triangular l (itself lower triangular).
void inv_lower3(const double* l, double* v) {
  std::fill(v, v + 9, 0.0);
  v[0] = 1.0 / l[0];
  v[4] = 1.0 / l[4];
  v[8] = 1.0 / l[8];
  v[3] = -l[3] * v[0] / l[4];
  v[7] = -l[7] * v[4] / l[8];
  v[6] = -(l[6] * v[0] + l[7] * v[3]) / l[8];
}

}  // namespace

void BlockCholesky::analyze(std::size_t n, std::span<const std::pair<std::uint32_t, std::uint32_t>> pairs) {
  // The ordering and the symbolic factorisation depend on the set of blocks alone: the same
  // set as the last analyze() (a network whose filaments kept their beads) keeps them, and
  // only where each input pair is stored is looked up again. The sets are equal when every
  // input block is in the stored pattern and they fill all of its off-diagonal blocks.
  for (const auto& [i, j] : pairs)
    if (i >= n || j >= n || i == j)
      throw std::invalid_argument("BlockCholesky: block (" + std::to_string(i) + ", " + std::to_string(j) +
                                  ") is not an off-diagonal block of a " + std::to_string(n) + "-bead matrix");
  if (analyzed_ && n == n_) {
    seen_.resize(ai_.size(), 0);
    if (++stamp_ == 0) {  // (after 2^32 calls)
      std::fill(seen_.begin(), seen_.end(), 0u);
      stamp_ = 1;
    }
    std::size_t distinct = 0;
    bool inside = true;
    pair_slots_.resize(pairs.size());
    for (std::size_t q = 0; q < pairs.size() && inside; ++q) {
      const std::optional<Slot> s = find_slot(pairs[q].first, pairs[q].second);
      inside = s.has_value();
      if (!inside) break;
      if (seen_[s->index] != stamp_) seen_[s->index] = stamp_, ++distinct;
      pair_slots_[q] = *s;
    }
    if (inside && distinct + n == ai_.size()) {
      clear_values();
      std::fill(x_.begin(), x_.end(), 0.0);  // (factorize expects it zero; a failed one may not leave it so)
      return;
    }
  }
  analyzed_ = false;
  n_ = n;
  const auto ni = static_cast<int>(n);
  // Fill-reducing order of the bead graph.
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(pairs.size() + n);
  for (const auto& [i, j] : pairs) t.emplace_back(static_cast<int>(std::max(i, j)), static_cast<int>(std::min(i, j)), 1.0);
  for (int i = 0; i < ni; ++i) t.emplace_back(i, i, 1.0);
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> g(ni, ni);
  g.setFromTriplets(t.begin(), t.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int>()(g.selfadjointView<Eigen::Lower>(), perm);
  order_.assign(perm.indices().data(), perm.indices().data() + n);  // order_[new] = old
  pos_.assign(n, 0);
  for (std::uint32_t k = 0; k < n; ++k) pos_[order_[k]] = k;

  // Upper triangle of P A P^T by columns (counting sort of the entries by column, then by
  // row within each column), remembering where each input pair went.
  const std::size_t np = pairs.size();
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::uint32_t k = 0; k < n; ++k) ++start[k + 1];  // the diagonal
  for (const auto& [i, j] : pairs) ++start[std::max(pos_[i], pos_[j]) + 1];
  for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
  struct Entry {
    std::uint32_t row, input;  // input: index in pairs, or np + k for the diagonal of column k
    bool operator<(const Entry& o) const { return row < o.row || (row == o.row && input < o.input); }
  };
  std::vector<Entry> entries(start[n]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t k = 0; k < n; ++k) entries[fill[k]++] = {k, static_cast<std::uint32_t>(np + k)};
    for (std::size_t q = 0; q < np; ++q) {
      const std::uint32_t a = pos_[pairs[q].first], b = pos_[pairs[q].second];
      entries[fill[std::max(a, b)]++] = {std::min(a, b), static_cast<std::uint32_t>(q)};
    }
  }
  ap_.assign(n + 1, 0);
  ai_.clear();
  ai_.reserve(entries.size());
  pair_slots_.resize(np);
  for (std::uint32_t k = 0; k < n; ++k) {
    std::sort(entries.begin() + start[k], entries.begin() + start[k + 1]);
    for (std::uint32_t q = start[k]; q < start[k + 1]; ++q) {
      const Entry& e = entries[q];
      if (q == start[k] || e.row != entries[q - 1].row) ai_.push_back(e.row);
      if (e.input < np) {
        const std::uint32_t a = pos_[pairs[e.input].first], b = pos_[pairs[e.input].second];
        pair_slots_[e.input] = {static_cast<std::uint32_t>(ai_.size() - 1), a > b};
      }
    }
    ap_[k + 1] = static_cast<std::uint32_t>(ai_.size());
  }
  ax_.assign(9 * ai_.size(), 0.0);

  // Elimination tree (Davis, cs_etree) and the row patterns of L (cs_ereach) for the
  // column counts.
  parent_.assign(n, -1);
  std::vector<std::int32_t> ancestor(n, -1);
  for (std::uint32_t k = 0; k < n; ++k)
    for (std::uint32_t p = ap_[k]; p < ap_[k + 1]; ++p)
      for (std::int32_t i = static_cast<std::int32_t>(ai_[p]); i != -1 && i < static_cast<std::int32_t>(k);) {
        const std::int32_t next = ancestor[i];
        ancestor[i] = static_cast<std::int32_t>(k);
        if (next == -1) parent_[i] = static_cast<std::int32_t>(k);
        i = next;
      }
  mark_.assign(n, -1);
  stack_.assign(n, 0);
  std::vector<std::uint32_t> count(n, 1);  // the diagonal block
  for (std::uint32_t k = 0; k < n; ++k) {
    mark_[k] = static_cast<std::int32_t>(k);
    for (std::uint32_t p = ap_[k]; p < ap_[k + 1]; ++p)
      for (std::int32_t i = static_cast<std::int32_t>(ai_[p]); mark_[i] != static_cast<std::int32_t>(k); i = parent_[i]) {
        mark_[i] = static_cast<std::int32_t>(k);
        ++count[i];
      }
  }
  lp_.assign(n + 1, 0);
  for (std::uint32_t k = 0; k < n; ++k) lp_[k + 1] = lp_[k] + count[k];
  li_.assign(lp_[n], 0);
  lx_.assign(9 * static_cast<std::size_t>(lp_[n]), 0.0);
  dinv_.assign(9 * n, 0.0);
  x_.assign(9 * n, 0.0);
  fill_.assign(n, 0);
  y_.assign(3 * n, 0.0);
  analyzed_ = true;
}

std::optional<BlockCholesky::Slot> BlockCholesky::find_slot(std::uint32_t i, std::uint32_t j) const {
  const std::uint32_t a = pos_.at(i), b = pos_.at(j);
  const std::uint32_t col = std::max(a, b), row = std::min(a, b);
  const auto first = ai_.begin() + ap_[col], last = ai_.begin() + ap_[col + 1];
  const auto it = std::lower_bound(first, last, row);
  if (it == last || *it != row) return std::nullopt;
  return Slot{static_cast<std::uint32_t>(it - ai_.begin()), a > b};
}

BlockCholesky::Slot BlockCholesky::slot(std::uint32_t i, std::uint32_t j) const {
  if (const std::optional<Slot> s = find_slot(i, j)) return *s;
  throw std::invalid_argument("BlockCholesky: block (" + std::to_string(i) + ", " + std::to_string(j) +
                              ") is not in the pattern");
}

void BlockCholesky::clear_values() { std::fill(ax_.begin(), ax_.end(), 0.0); }

void BlockCholesky::factorize() {
  const std::size_t n = n_;
  for (std::uint32_t k = 0; k < n; ++k) fill_[k] = lp_[k];
  std::fill(mark_.begin(), mark_.end(), -1);
  for (std::uint32_t k = 0; k < n; ++k) {
    // Pattern of row k of L in topological order: stack_[top, n).
    std::size_t top = n;
    mark_[k] = static_cast<std::int32_t>(k);
    for (std::uint32_t p = ap_[k]; p < ap_[k + 1]; ++p) {
      std::size_t len = 0;
      for (std::int32_t i = static_cast<std::int32_t>(ai_[p]); mark_[i] != static_cast<std::int32_t>(k); i = parent_[i]) {
        stack_[len++] = static_cast<std::uint32_t>(i);
        mark_[i] = static_cast<std::int32_t>(k);
      }
      while (len > 0) stack_[--top] = stack_[--len];
    }
    // x = column k of the permuted A (rows <= k).
    for (std::uint32_t p = ap_[k]; p < ap_[k + 1]; ++p) std::copy_n(&ax_[9 * p], 9, &x_[9 * ai_[p]]);
    B3 d;
    std::copy_n(&x_[9 * k], 9, d);
    std::fill_n(&x_[9 * k], 9, 0.0);
    for (std::size_t t = top; t < n; ++t) {
      const std::uint32_t j = stack_[t];
      B3 z;  // L_kj^T = L_jj^-1 (A_jk - sum_m L_jm L_km^T)
      mul(&dinv_[9 * j], &x_[9 * j], z);
      std::fill_n(&x_[9 * j], 9, 0.0);
      for (std::uint32_t p = lp_[j] + 1; p < fill_[j]; ++p) sub_mul(&lx_[9 * p], z, &x_[9 * li_[p]]);
      sub_ata(z, d);
      const std::uint32_t p = fill_[j]++;
      li_[p] = k;
      double* l = &lx_[9 * p];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) l[3 * r + c] = z[3 * c + r];
    }
    const std::uint32_t p = fill_[k]++;
    li_[p] = k;
    if (!chol3(d, &lx_[9 * p]))
      throw std::runtime_error("BlockCholesky: the matrix is not positive definite (pivot block of bead " +
                               std::to_string(order_[k]) + ")");
    inv_lower3(&lx_[9 * p], &dinv_[9 * k]);
  }
}

void BlockCholesky::solve(std::span<const double> b, std::span<double> x) const {
  const std::size_t n = n_;
  if (b.size() != 3 * n || x.size() != 3 * n)
    throw std::invalid_argument("BlockCholesky::solve: expected " + std::to_string(3 * n) + " entries");
  double* y = y_.data();
  // (Triples copied element by element: std::copy_n of three doubles became a memcpy call.)
  for (std::size_t k = 0; k < n; ++k) {
    const double* from = &b[3 * order_[k]];
    y[3 * k] = from[0], y[3 * k + 1] = from[1], y[3 * k + 2] = from[2];
  }
  for (std::size_t j = 0; j < n; ++j) {
    double v[3];
    mulv(&dinv_[9 * j], &y[3 * j], v);
    std::copy_n(v, 3, &y[3 * j]);
    for (std::uint32_t p = lp_[j] + 1; p < lp_[j + 1]; ++p) sub_mulv(&lx_[9 * p], v, &y[3 * li_[p]]);
  }
  for (std::size_t j = n; j-- > 0;) {
    double* yj = &y[3 * j];
    for (std::uint32_t p = lp_[j] + 1; p < lp_[j + 1]; ++p) sub_mulv_t(&lx_[9 * p], &y[3 * li_[p]], yj);
    double v[3];
    mulv_t(&dinv_[9 * j], yj, v);
    std::copy_n(v, 3, yj);
  }
  for (std::size_t k = 0; k < n; ++k) {
    double* to = &x[3 * order_[k]];
    to[0] = y[3 * k], to[1] = y[3 * k + 1], to[2] = y[3 * k + 2];
  }
}

}  // namespace cytoquake::sim

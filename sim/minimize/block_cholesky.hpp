#pragma once
// Sparse Cholesky factorisation of a symmetric positive-definite matrix made of 3 x 3 blocks
// (one block row and column per bead): P A P^T = L L^T, L block lower triangular with lower
// triangular diagonal blocks, P a fill-reducing permutation (approximate minimum degree on the
// bead graph, Eigen's AMD). Up-looking, as CSparse's cs_chol (T. A. Davis, Direct Methods for
// Sparse Linear Systems, SIAM 2006, Sec. 4.4-4.7), with dense 3 x 3 arithmetic in place of
// scalars: every bead's three coordinates share one sparsity pattern, so the index work is a
// ninth of a scalar factorisation's (docs/performance.md: half the time of Eigen's scalar
// simplicial LDL^T on the C33 preconditioner).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace cytoquake::sim {

class BlockCholesky {
 public:
  /// Where block (i, j) of A is stored: values()[9 * index ...], row-major, holding A_ij, or
  /// A_ij^T (= A_ji) when `transposed`.
  struct Slot {
    std::uint32_t index;
    bool transposed;
  };

  /// The pattern: n beads, `pairs` the off-diagonal blocks (i, j), i != j, as unordered pairs
  /// (duplicates and both orders allowed). Diagonal blocks are always present. Values are zero.
  void analyze(std::size_t n, std::span<const std::pair<std::uint32_t, std::uint32_t>> pairs);
  /// slot(pairs[q].first, pairs[q].second) for the pairs of the last analyze(), in order.
  std::span<const Slot> pair_slots() const { return pair_slots_; }
  /// slot(i, i).
  Slot diagonal_slot(std::uint32_t i) const { return {ap_[pos_.at(i) + 1] - 1, false}; }

  std::size_t size() const { return n_; }
  /// Storage of block (i, j); i, j < size(), and (i, j) in the pattern or i == j.
  Slot slot(std::uint32_t i, std::uint32_t j) const;
  /// The same, or nothing when (i, j) is not in the pattern (i, j < size()).
  std::optional<Slot> find_slot(std::uint32_t i, std::uint32_t j) const;
  /// The stored blocks of A, 9 doubles each.
  std::span<double> values() { return ax_; }
  void clear_values();

  /// Factorises the stored A. Throws std::runtime_error when a pivot block is not positive
  /// definite (A is not SPD).
  void factorize();
  /// x = A^-1 b (3 n entries each); x may alias b.
  void solve(std::span<const double> b, std::span<double> x) const;

  /// Blocks in L (including the diagonal ones).
  std::size_t factor_blocks() const { return li_.size(); }

 private:
  std::size_t n_ = 0;
  bool analyzed_ = false;
  std::vector<std::uint32_t> seen_;  // analyze: the stored blocks an input pair maps to, by stamp
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> order_, pos_;  // order_[new] = old bead, pos_[old] = new
  // A in the permuted order, upper triangle by columns: column k holds rows i <= k.
  std::vector<std::uint32_t> ap_, ai_;
  std::vector<Slot> pair_slots_;
  std::vector<double> ax_;
  std::vector<std::int32_t> parent_;  // elimination tree
  std::vector<std::uint32_t> lp_, li_;
  std::vector<double> lx_, dinv_;  // L blocks (9 each); inverses of the diagonal blocks
  // Workspace of factorize (mutable state of one call).
  std::vector<double> x_;
  std::vector<std::uint32_t> stack_, fill_;
  std::vector<std::int32_t> mark_;
  mutable std::vector<double> y_;
};

}  // namespace cytoquake::sim

#pragma once
// Excluded-volume pair results of the last exact evaluation, keyed by the pair's geometry.
//
// A pair's energy and gradient are a function of its four bead positions alone (in element
// order), so a pair whose twelve coordinates are bit for bit those of a stored one has bit
// for bit the stored result: reusing it changes no number. Between the exact evaluation at
// the end of one cycle's minimisation and the one at the start of the next, only the beads
// the chemistry moved (growing and shrinking ends) change, so most pairs are found here.
// Open addressing on a hash of the coordinates' bits; one generation at a time. Entries are
// kept in the order they were added (the pairs' element order), and the next evaluation
// visits its pairs in nearly that order, so a lookup first tries the entry after the last one
// found (sequential memory instead of two random accesses and a hash).
#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace cytoquake::sim {

class PairMemo {
 public:
  using Coords = std::array<double, 12>;  ///< the four beads' coordinates, nm
  /// A pair's key: the coordinates at x of its beads, in element order.
  static Coords coords_of(std::span<const double> x, const std::array<std::uint32_t, 4>& beads) {
    Coords y;
    for (std::size_t k = 0; k < 4; ++k)
      for (std::size_t c = 0; c < 3; ++c) y[3 * k + c] = x[3 * beads[k] + c];
    return y;
  }
  struct Entry {
    Coords y;
    double energy;                ///< pN nm
    std::array<double, 12> grad;  ///< pN
    double distance;              ///< segment distance, nm
  };

  /// The stored entry with exactly these coordinates, or nullptr. `cursor` (start at 0) is
  /// where the caller's previous lookup left off: the entry there is tried first.
  const Entry* find(const Coords& y, std::size_t& cursor) const {
    if (cursor < entries_.size() && same(entries_[cursor].y, y)) return &entries_[cursor++];
    if (slots_.empty()) return nullptr;
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t s = hash(y) & mask;; s = (s + 1) & mask) {
      const std::int32_t k = slots_[s];
      if (k < 0) return nullptr;
      if (same(entries_[static_cast<std::size_t>(k)].y, y)) {
        cursor = static_cast<std::size_t>(k) + 1;
        return &entries_[static_cast<std::size_t>(k)];
      }
    }
  }
  const Entry* find(const Coords& y) const {
    std::size_t cursor = entries_.size();
    return find(y, cursor);
  }

  /// Starts a new generation for up to n entries (the old ones stay findable until commit).
  void begin(std::size_t n) {
    next_entries_.clear();
    next_entries_.reserve(n);
    std::size_t cap = 16;
    while (cap < 2 * n) cap *= 2;
    next_slots_.assign(cap, -1);
  }
  /// Adds an entry to the new generation (a repeated key keeps the first).
  void add(const Entry& e) {
    if (next_entries_.size() * 2 >= next_slots_.size()) return;  // full: not stored
    if (index_new(next_entries_, e.y, next_entries_.size())) next_entries_.push_back(e);
  }
  /// A new generation made of `entries` (taken over, not copied) replaces the old at once:
  /// the same as begin(n), add() of each entry and commit(). (A repeated key stays in the
  /// list, where only the order-following lookup can meet it; a key's result is a function of
  /// the key, so either copy is the same.)
  void replace(std::vector<Entry>&& entries) {
    std::size_t cap = 16;
    while (cap < 2 * entries.size()) cap *= 2;
    next_slots_.assign(cap, -1);
    for (std::size_t k = 0; k < entries.size(); ++k) index_new(entries, entries[k].y, k);
    entries_ = std::move(entries);
    slots_.swap(next_slots_);
    next_entries_.clear();
  }
  /// The new generation replaces the old.
  void commit() {
    entries_.swap(next_entries_);
    slots_.swap(next_slots_);
  }
  std::size_t size() const { return entries_.size(); }

 private:
  static std::uint64_t hash(const Coords& y) {
    std::uint64_t h = 0x243f6a8885a308d3ull;
    for (double v : y) {
      h ^= std::bit_cast<std::uint64_t>(v);
      h *= 0x9e3779b97f4a7c15ull;
      h ^= h >> 29;
    }
    return h;
  }
  // Points a free slot of next_slots_ at entry k for key y and returns true, or returns false
  // when `entries` already holds y at an indexed slot.
  bool index_new(const std::vector<Entry>& entries, const Coords& y, std::size_t k) {
    const std::size_t mask = next_slots_.size() - 1;
    for (std::size_t s = hash(y) & mask;; s = (s + 1) & mask) {
      const std::int32_t q = next_slots_[s];
      if (q < 0) {
        next_slots_[s] = static_cast<std::int32_t>(k);
        return true;
      }
      if (same(entries[static_cast<std::size_t>(q)].y, y)) return false;
    }
  }
  static bool same(const Coords& a, const Coords& b) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
    return true;
  }

  std::vector<Entry> entries_, next_entries_;
  std::vector<std::int32_t> slots_, next_slots_;
};

}  // namespace cytoquake::sim

#pragma once
// Exact stochastic simulation by the Next Reaction Method (Gibson & Bruck, J. Phys. Chem. A
// 104, 1876 (2000)), in the formulation with per-reaction internal times of Anderson
// (J. Chem. Phys. 127, 214107 (2007)), which handles propensities that drop to zero and come
// back without redrawing:
//
//   every reaction k keeps a unit-rate exponential budget R_k and a reference time t_k, and
//   fires at tau_k = t_k + R_k / a_k. When a_k changes at time t without k firing,
//   R_k -= a_k_old (t - t_k) and t_k = t (equivalent to Gibson-Bruck's rescaling
//   tau' = t + (a_old / a_new)(tau - t)); when k fires, R_k is redrawn.
//
// Only the propensities of the reactions that depend on a fired one are recomputed (the
// dependency graph comes from the ReactionSystem), and the next event is found with an
// indexed priority queue: O(log M) per event. The RNG is passed in; a uniform deviate is
// built from the engine's raw 64-bit output (std::mt19937_64 is fully specified by the
// standard), so a seed gives the same trajectory on every platform.
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "sim/chemistry/indexed_priority_queue.hpp"

namespace cytoquake::sim {

/// What the NRM drives: a set of reactions with propensities (1/s) that depend on a state
/// the system owns.
class ReactionSystem {
 public:
  virtual ~ReactionSystem() = default;
  virtual std::size_t num_reactions() const = 0;
  /// Current propensity of reaction r, 1/s (>= 0, finite).
  virtual double propensity(std::size_t r) const = 0;
  /// Applies reaction r to the state.
  virtual void fire(std::size_t r) = 0;
  /// Reactions whose propensity may change when r fires (r itself need not be listed).
  virtual std::span<const std::uint32_t> dependents(std::size_t r) const = 0;
};

/// Unit exponential deviate from the raw output of the engine (53 random bits).
double unit_exponential(std::mt19937_64& rng);

/// Per-reaction state of the method, for checkpoints.
struct ReactionState {
  double budget;          ///< remaining unit-rate exponential budget
  double reference_time;  ///< s
  double propensity;      ///< 1/s, as last read
};

class NextReactionMethod {
 public:
  /// Starts at t0: every reaction gets a fresh budget (draws from rng).
  NextReactionMethod(ReactionSystem& system, std::mt19937_64& rng, double t0 = 0.0);
  /// Resumes from a checkpoint: state() of a system with the same reactions, taken at time
  /// t. Draws nothing, so a restored engine and RNG continue exactly where they stopped.
  NextReactionMethod(ReactionSystem& system, std::mt19937_64& rng, const std::vector<ReactionState>& s, double t);

  double time() const { return t_; }
  /// Time of the next event (infinity if every propensity is zero).
  double next_event_time() const { return queue_.top_time(); }

  /// Re-reads the number of reactions (new ones get a fresh budget) and every propensity.
  /// Call after changes of the state made outside fire(), e.g. mechanics.
  void refresh_all();
  /// Re-reads the propensity of one reaction after an outside change.
  void refresh(std::size_t r);

  /// Fires every event with time <= t_end, in order; the clock ends at t_end. Calls
  /// on_event(r, t) after each firing. Returns the number of events.
  template <class OnEvent>
  std::size_t run_until(double t_end, OnEvent&& on_event);
  std::size_t run_until(double t_end) {
    return run_until(t_end, [](std::size_t, double) {});
  }

  /// Fires exactly the next event (if any, and whatever its time). Returns its reaction, or
  /// num_reactions() if none can fire.
  std::size_t step();

  /// Budgets, reference times and propensities of every reaction, for checkpoints.
  std::vector<ReactionState> state() const;

 private:
  void set_propensity(std::size_t r, double a);
  void reschedule(std::size_t r);
  void fire_top();
  void restore(const std::vector<ReactionState>& s, double t);

  ReactionSystem& sys_;
  std::mt19937_64& rng_;
  double t_;
  std::vector<double> budget_, tref_, a_;
  IndexedPriorityQueue queue_;
};

template <class OnEvent>
std::size_t NextReactionMethod::run_until(double t_end, OnEvent&& on_event) {
  std::size_t n = 0;
  while (queue_.top_time() <= t_end) {
    const std::size_t r = queue_.top();
    fire_top();
    on_event(r, t_);
    ++n;
  }
  t_ = t_end;
  return n;
}

}  // namespace cytoquake::sim

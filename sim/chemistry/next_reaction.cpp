#include "sim/chemistry/next_reaction.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cytoquake::sim {

double unit_exponential(std::mt19937_64& rng) {
  constexpr double kTwoToMinus53 = 1.0 / 9007199254740992.0;
  // u in (0, 1]: -log(u) is finite and >= 0.
  const double u = (static_cast<double>(rng() >> 11) + 1.0) * kTwoToMinus53;
  return -std::log(u);
}

NextReactionMethod::NextReactionMethod(ReactionSystem& system, std::mt19937_64& rng, double t0)
    : sys_(system), rng_(rng), t_(t0) {
  refresh_all();
}

NextReactionMethod::NextReactionMethod(ReactionSystem& system, std::mt19937_64& rng,
                                       const std::vector<ReactionState>& s, double t)
    : sys_(system), rng_(rng), t_(t) {
  restore(s, t);
}

void NextReactionMethod::refresh_all() {
  const std::size_t n = sys_.num_reactions();
  const std::size_t old = a_.size();
  if (n < old) {
    budget_.resize(n);
    tref_.resize(n);
    a_.resize(n);
    queue_.resize(n);
  }
  for (std::size_t r = old; r < n; ++r) {
    budget_.push_back(unit_exponential(rng_));
    tref_.push_back(t_);
    a_.push_back(0.0);
  }
  queue_.resize(n);
  for (std::size_t r = 0; r < n; ++r) set_propensity(r, sys_.propensity(r));
}

void NextReactionMethod::refresh(std::size_t r) {
  if (r >= a_.size()) throw std::out_of_range("NextReactionMethod::refresh: reaction out of range");
  set_propensity(r, sys_.propensity(r));
}

void NextReactionMethod::set_propensity(std::size_t r, double a) {
  if (!(a >= 0.0) || !std::isfinite(a))
    throw std::runtime_error("reaction " + std::to_string(r) + ": propensity " + std::to_string(a) +
                             " is not finite and >= 0");
  // Spend the budget used up at the old rate since the reference time.
  budget_[r] -= a_[r] * (t_ - tref_[r]);
  if (budget_[r] < 0.0) budget_[r] = 0.0;  // round-off only: the event time was not passed
  tref_[r] = t_;
  a_[r] = a;
  reschedule(r);
}

void NextReactionMethod::reschedule(std::size_t r) {
  queue_.set(r, a_[r] > 0.0 ? tref_[r] + budget_[r] / a_[r] : IndexedPriorityQueue::kNever);
}

void NextReactionMethod::fire_top() {
  const std::size_t r = queue_.top();
  t_ = queue_.top_time();
  sys_.fire(r);
  budget_[r] = unit_exponential(rng_);
  tref_[r] = t_;
  a_[r] = sys_.propensity(r);
  reschedule(r);
  for (const std::uint32_t d : sys_.dependents(r))
    if (d != r) set_propensity(d, sys_.propensity(d));
}

std::size_t NextReactionMethod::step() {
  if (!(queue_.top_time() < IndexedPriorityQueue::kNever)) return sys_.num_reactions();
  const std::size_t r = queue_.top();
  fire_top();
  return r;
}

std::vector<ReactionState> NextReactionMethod::state() const {
  std::vector<ReactionState> s(a_.size());
  for (std::size_t r = 0; r < a_.size(); ++r) s[r] = {budget_[r], tref_[r], a_[r]};
  return s;
}

void NextReactionMethod::restore(const std::vector<ReactionState>& s, double t) {
  if (s.size() != sys_.num_reactions())
    throw std::invalid_argument("NextReactionMethod::restore: " + std::to_string(s.size()) + " reactions saved, " +
                                std::to_string(sys_.num_reactions()) + " in the system");
  t_ = t;
  budget_.resize(s.size());
  tref_.resize(s.size());
  a_.resize(s.size());
  queue_.resize(s.size());
  for (std::size_t r = 0; r < s.size(); ++r) {
    budget_[r] = s[r].budget;
    tref_[r] = s[r].reference_time;
    a_[r] = s[r].propensity;
    reschedule(r);
  }
}

}  // namespace cytoquake::sim

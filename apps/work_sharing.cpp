#include "apps/work_sharing.hpp"

namespace cytoquake::app {

std::vector<std::string> run_items(const stability::SlepcSession& session, std::size_t n, bool spread,
                                   const std::function<std::string(std::size_t)>& work) {
  std::vector<std::string> mine;
  const auto nproc = static_cast<std::size_t>(session.size());
  const auto me = static_cast<std::size_t>(session.rank());
  if (!spread || nproc == 1) {
    for (std::size_t k = 0; k < n; ++k) mine.push_back(work(k));
    return mine;
  }
  for (std::size_t k = me; k < n; k += nproc) mine.push_back(work(k));
  // gather() orders by process: process r's items r, r + P, ... follow those of 0 .. r-1.
  const std::vector<std::string> all = session.gather(mine);
  if (me != 0) return {};
  std::vector<std::size_t> first(nproc + 1, 0);
  for (std::size_t r = 0; r < nproc; ++r) first[r + 1] = first[r] + (r < n ? (n - r + nproc - 1) / nproc : 0);
  std::vector<std::string> ordered(n);
  for (std::size_t k = 0; k < n; ++k) ordered[k] = all.at(first[k % nproc] + k / nproc);
  return ordered;
}

}  // namespace cytoquake::app

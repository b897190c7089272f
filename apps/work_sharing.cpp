#include "apps/work_sharing.hpp"

#include <map>

namespace cytoquake::app {

void run_items(stability::SlepcSession& session, std::size_t n, bool spread,
               const std::function<std::string(std::size_t)>& work,
               const std::function<void(std::size_t, const std::string&)>& deliver) {
  const auto nproc = static_cast<std::size_t>(session.size());
  const auto me = static_cast<std::size_t>(session.rank());
  if (!spread || nproc == 1) {
    for (std::size_t k = 0; k < n; ++k) deliver(k, work(k));
    return;
  }
  if (me != 0) {
    for (std::size_t k = me; k < n; k += nproc) session.send(k, work(k));
    session.finish_sends();
    return;
  }
  // Process 0 works on its own items and, between them, takes what the others sent; it
  // delivers the longest run of finished items from the next one due.
  std::map<std::size_t, std::string> done;
  std::size_t next = 0;
  auto deliver_ready = [&] {
    for (auto it = done.find(next); it != done.end(); it = done.find(next)) {
      deliver(next, it->second);
      done.erase(it);
      ++next;
    }
  };
  auto take_arrived = [&] {
    std::uint64_t item = 0;
    std::string text;
    while (session.poll(item, text)) done.emplace(static_cast<std::size_t>(item), std::move(text));
  };
  for (std::size_t k = 0; k < n; k += nproc) {
    done.emplace(k, work(k));
    take_arrived();
    deliver_ready();
  }
  while (next < n) {
    std::uint64_t item = 0;
    std::string text;
    session.receive(item, text);
    done.emplace(static_cast<std::size_t>(item), std::move(text));
    deliver_ready();
  }
}

}  // namespace cytoquake::app

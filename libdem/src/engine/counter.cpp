#include "clumpkit/dem/engine/counter.hpp"

#include <fmt/format.h>

namespace clumpkit::dem {

std::vector<long> CounterState::totals() const {
  std::vector<long> n(seen.size(), 0);
  for (const auto& e : events) ++n[static_cast<std::size_t>(e.counter)];
  return n;
}

void update_counters(const World& w, const std::vector<Counter>& counters, CounterState& state) {
  state.seen.resize(counters.size());
  for (std::size_t c = 0; c < counters.size(); ++c) {
    auto& seen = state.seen[c];
    if (seen.size() < w.next_body_id) seen.resize(w.next_body_id, 0);
    for (const Body& b : w.bodies) {
      std::uint8_t& s = seen[b.id];
      if (s >= 2) continue;
      const bool in = counters[c].crossed(b.x);
      if (s == 0) s = in ? 3 : 1;
      else if (in) s = 2, state.events.push_back({w.time, static_cast<int>(c), b.id});
    }
  }
}

std::string counter_header(const std::vector<Counter>& counters) {
  std::string h;
  for (const auto& c : counters) h += ",count_" + c.name;
  return h;
}

std::string counter_row(const CounterState& state, std::size_t counters) {
  std::vector<long> n = state.totals();
  n.resize(counters, 0);
  std::string r;
  for (long k : n) r += fmt::format(",{}", k);
  return r;
}

std::string count_events_csv(const std::vector<Counter>& counters, const CounterState& state) {
  std::string out = "time_s,counter,body_id\n";
  for (const auto& e : state.events) out += fmt::format("{:.9g},{},{}\n", e.time, counters[static_cast<std::size_t>(e.counter)].name, e.body);
  return out;
}

}  // namespace clumpkit::dem

#include "termes/coordinator/Reservations.hpp"

#include <atomic>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "termes/sim/WorldRules.hpp"

namespace termes::coordinator {

namespace {
// Unique over every table, so that two copies that change differently never
// share a version.
// The first of a cell's stays (sorted by time) at `time` or later.
template <class Stays>
auto first_stay_from(const Stays& stays, int64_t time) {
  return std::lower_bound(stays.begin(), stays.end(), time,
                          [](const auto& a, int64_t t) { return a.time < t; });
}

uint64_t next_heights_version() {
  static std::atomic<uint64_t> counter{0};
  return ++counter;
}
}  // namespace

Reservations::Reservations(Grid grid, const HeightMap& start)
    : grid_(grid),
      base_(start.data(), start.data() + start.size()),
      stays_(grid.cells()),
      changes_(grid.cells()),
      last_use_(grid.cells(), -1),
      parked_(grid.cells(), kNobody),
      heights_version_(next_heights_version()) {}

int32_t Reservations::height(int32_t cell, int64_t time) const {
  const auto& ch = changes_[cell];
  // An action at tick t shows from time t + 1; lists are short and the
  // question is usually about the latest change, so scan from the back.
  for (auto it = ch.rbegin(); it != ch.rend(); ++it)
    if (it->tick < time) return it->height_after;
  return base_[cell];
}

std::pair<int32_t, int32_t> Reservations::height_range(int32_t cell, int64_t from) const {
  int32_t lo = height(cell, from);
  int32_t hi = lo;
  // A change at tick t shows from t + 1, so those at from - 1 or earlier are
  // in height(cell, from) already.
  const auto& ch = changes_[cell];
  for (auto it = ch.rbegin(); it != ch.rend() && it->tick >= from; ++it) {
    lo = std::min(lo, it->height_after);
    hi = std::max(hi, it->height_after);
  }
  return {lo, hi};
}

int32_t Reservations::occupant(int32_t cell, int64_t time) const {
  if (parked_[cell] != kNobody) return parked_[cell];
  const auto& s = stays_[cell];
  auto it = first_stay_from(s, time);
  return it != s.end() && it->time == time && !ghosted(*it) ? it->robot : kNobody;
}

int64_t Reservations::latest_listed_use(int32_t cell) const {
  const auto& s = stays_[cell];
  auto it = s.rbegin();
  while (it != s.rend() && ghosted(*it)) ++it;
  // The past that forget_before dropped no longer matters: plans start now.
  return std::max(it == s.rend() ? int64_t{-1} : it->time,
                  changes_[cell].empty() ? int64_t{-1} : changes_[cell].back().tick);
}

bool Reservations::acted_around(int32_t cell, int64_t time) const {
  for (auto it = changes_[cell].rbegin(); it != changes_[cell].rend(); ++it) {
    if (it->tick == time || it->tick == time - 1) return true;
    if (it->tick < time - 1) break;
  }
  return false;
}

void Reservations::free_times(int32_t cell, int64_t from, int32_t robot,
                              std::vector<std::pair<int64_t, int64_t>>& out) const {
  out.clear();
  if (parked_[cell] != kNobody && parked_[cell] != robot) return;
  const auto& s = stays_[cell];
  const auto& ch = changes_[cell];
  auto si = first_stay_from(s, from);
  // An action at tick t blocks times t and t + 1.
  auto ci = std::lower_bound(ch.begin(), ch.end(), from - 1,
                             [](const Change& a, int64_t t) { return a.tick < t; });
  int64_t next_free = from;                 // the first time not yet known to be blocked
  auto block = [&](int64_t a, int64_t b) {  // times [a, b] are blocked
    if (a > next_free) out.emplace_back(next_free, a - 1);
    next_free = std::max(next_free, b + 1);
  };
  while (si != s.end() || ci != ch.end()) {
    if (si != s.end() && (si->robot == robot || ghosted(*si))) {
      ++si;
      continue;
    }
    if (ci == ch.end() || (si != s.end() && si->time <= ci->tick)) {
      block(si->time, si->time);
      ++si;
    } else {
      block(ci->tick, ci->tick + 1);
      ++ci;
    }
  }
  out.emplace_back(next_free, std::numeric_limits<int64_t>::max());
}

void Reservations::ghost(int32_t robot, int64_t time) {
  if (ghosts_ == kMaxGhosts) throw std::logic_error("reservation: more than four robots ghosted");
  ghost_[ghosts_] = robot;
  ghost_from_[ghosts_] = time;
  ++ghosts_;
}

void Reservations::reserve_position(int32_t robot, int32_t cell, int64_t time) {
  if (ghosts_ != 0) throw std::logic_error("reservation: a promise while a robot is ghosted");
  auto& s = stays_[cell];
  auto it = first_stay_from(s, time);
  if (it != s.end() && it->time == time && it->robot != robot)
    throw std::logic_error("reservation: two robots promised one cell at one time");
  if (it == s.end() || it->time != time) s.insert(it, Stay{time, robot});
  last_use_[cell] = std::max(last_use_[cell], time);
}

void Reservations::reserve_action(int32_t cell, int64_t tick, int32_t delta) {
  if (ghosts_ != 0) throw std::logic_error("reservation: a promise while a robot is ghosted");
  if (tick <= last_use_[cell])
    throw std::logic_error("reservation: a block action before a promised use of its cell");
  const int32_t before = height(cell, tick + 1);
  changes_[cell].push_back(Change{tick, before + delta});
  last_use_[cell] = tick;
  heights_version_ = next_heights_version();
}

void Reservations::withdraw_last_action(int32_t cell, int64_t tick) {
  if (ghosts_ != 0) throw std::logic_error("reservation: a withdrawal while a robot is ghosted");
  if (changes_[cell].empty() || changes_[cell].back().tick != tick || last_use_[cell] != tick)
    throw std::logic_error("reservation: withdrawing a block action something relies on");
  changes_[cell].pop_back();
  last_use_[cell] = latest_listed_use(cell);
  heights_version_ = next_heights_version();
}

void Reservations::release(int32_t robot, int64_t time) {
  if (ghosts_ != 0) throw std::logic_error("reservation: release() while a robot is ghosted");
  for (int32_t c = 0; c < grid_.cells(); ++c) {
    auto& s = stays_[c];
    const auto end = std::remove_if(
        s.begin(), s.end(), [&](const Stay& a) { return a.robot == robot && a.time >= time; });
    if (end == s.end()) continue;
    s.erase(end, s.end());
    last_use_[c] = latest_listed_use(c);
  }
}

std::optional<sim::Stranding> Reservations::first_stranding(int64_t from) const {
  if (ghosts_ != 0)
    throw std::logic_error("reservation: first_stranding() while a robot is ghosted");
  struct Shown {  // a block action, from the time it shows
    int64_t time;
    int32_t cell;
    int32_t height;
  };
  struct At {
    int32_t cell;
    int32_t robot;
  };
  // Called for every trip: the buffers stay between calls.
  thread_local std::vector<int32_t> h, exit_gen, seen_gen, queue, parked;
  thread_local std::vector<Shown> shown;
  thread_local std::vector<std::vector<At>> at;  // by time - from
  const auto n = static_cast<size_t>(grid_.cells());
  h.resize(n);
  exit_gen.assign(n, 0);
  seen_gen.assign(n, 0);
  shown.clear();
  parked.clear();
  for (auto& v : at) v.clear();
  for (int32_t c = 0; c < grid_.cells(); ++c) {
    h[c] = height(c, from);
    if (parked_[c] != kNobody) parked.push_back(c);
    for (const Change& ch : changes_[c])
      if (ch.tick >= from) shown.push_back(Shown{ch.tick + 1, c, ch.height_after});
    const auto& s = stays_[c];
    for (auto it = first_stay_from(s, from); it != s.end(); ++it) {
      const auto slot = static_cast<size_t>(it->time - from);
      if (slot >= at.size()) at.resize(slot + 1);
      at[slot].push_back(At{c, it->robot});
    }
  }
  std::sort(shown.begin(), shown.end(),
            [](const Shown& a, const Shown& b) { return a.time < b.time; });
  // Cells known to have a walk off the grid on the current heights carry
  // the current generation; steps are symmetric, so every cell a search
  // from them meets has one too.
  int32_t gen = 1, search = 0;
  auto walks_off = [&](int32_t start) {
    if (exit_gen[start] == gen) return true;
    ++search;
    queue.clear();
    queue.push_back(start);
    seen_gen[start] = search;
    int32_t nb[4];
    bool out = false;
    for (size_t q = 0; q < queue.size() && !out; ++q) {
      const int32_t v = queue[q];
      if (exit_gen[v] == gen || (grid_.is_boundary(v) && sim::WorldRules::can_enter(h[v]))) {
        out = true;
        break;
      }
      for (int i = 0, k = grid_.neighbours(v, nb); i < k; ++i)
        if (seen_gen[nb[i]] != search && sim::WorldRules::can_step(h[v], h[nb[i]])) {
          seen_gen[nb[i]] = search;
          queue.push_back(nb[i]);
        }
    }
    if (out)
      for (int32_t v : queue) exit_gen[v] = gen;
    return out;
  };
  auto parked_stranded = [&](int64_t time) -> std::optional<sim::Stranding> {
    for (int32_t c : parked)
      if (!walks_off(c)) return sim::Stranding{time, parked_[c], c, h[c]};
    return std::nullopt;
  };
  if (auto s = parked_stranded(from)) return s;
  size_t next = 0;
  for (size_t slot = 0; slot < at.size(); ++slot) {
    if (at[slot].empty()) continue;
    const int64_t time = from + static_cast<int64_t>(slot);
    if (next < shown.size() && shown[next].time <= time) {
      for (; next < shown.size() && shown[next].time <= time; ++next)
        h[shown[next].cell] = shown[next].height;
      ++gen;
      if (auto s = parked_stranded(time)) return s;
    }
    for (const At& a : at[slot])
      if (!walks_off(a.cell)) return sim::Stranding{time, a.robot, a.cell, h[a.cell]};
  }
  return std::nullopt;
}

void Reservations::extend_quiet_from(int64_t time) { quiet_from_ = std::max(quiet_from_, time); }

void Reservations::forget_before(int64_t time) {
  heights_version_ = next_heights_version();
  for (int32_t c = 0; c < grid_.cells(); ++c) {
    auto& s = stays_[c];
    auto sit = first_stay_from(s, time);
    s.erase(s.begin(), sit);
    // Keep the change at time - 2 or later: acted_around() looks one tick back.
    auto& ch = changes_[c];
    size_t k = 0;
    while (k < ch.size() && ch[k].tick < time - 2) base_[c] = ch[k++].height_after;
    ch.erase(ch.begin(), ch.begin() + static_cast<std::ptrdiff_t>(k));
  }
}

}  // namespace termes::coordinator

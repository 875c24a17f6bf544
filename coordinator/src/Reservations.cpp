#include "termes/coordinator/Reservations.hpp"

#include <algorithm>
#include <stdexcept>

namespace termes::coordinator {

Reservations::Reservations(Grid grid, const HeightMap& start)
    : grid_(grid),
      base_(start.data(), start.data() + start.size()),
      stays_(grid.cells()),
      changes_(grid.cells()),
      last_use_(grid.cells(), -1),
      parked_(grid.cells(), kNobody) {}

int32_t Reservations::height(int32_t cell, int64_t time) const {
  const auto& ch = changes_[cell];
  // An action at tick t shows from time t + 1; lists are short and the
  // question is usually about the latest change, so scan from the back.
  for (auto it = ch.rbegin(); it != ch.rend(); ++it)
    if (it->tick < time) return it->height_after;
  return base_[cell];
}

int32_t Reservations::occupant(int32_t cell, int64_t time) const {
  if (parked_[cell] != kNobody) return parked_[cell];
  const auto& s = stays_[cell];
  auto it = std::lower_bound(s.begin(), s.end(), time,
                             [](const Stay& a, int64_t t) { return a.time < t; });
  return it != s.end() && it->time == time ? it->robot : kNobody;
}

bool Reservations::acted_around(int32_t cell, int64_t time) const {
  for (auto it = changes_[cell].rbegin(); it != changes_[cell].rend(); ++it) {
    if (it->tick == time || it->tick == time - 1) return true;
    if (it->tick < time - 1) break;
  }
  return false;
}

void Reservations::reserve_position(int32_t robot, int32_t cell, int64_t time) {
  auto& s = stays_[cell];
  auto it = std::lower_bound(s.begin(), s.end(), time,
                             [](const Stay& a, int64_t t) { return a.time < t; });
  if (it != s.end() && it->time == time && it->robot != robot)
    throw std::logic_error("reservation: two robots promised one cell at one time");
  if (it == s.end() || it->time != time) s.insert(it, Stay{time, robot});
  last_use_[cell] = std::max(last_use_[cell], time);
}

void Reservations::reserve_action(int32_t cell, int64_t tick, int32_t delta) {
  if (tick <= last_use_[cell])
    throw std::logic_error("reservation: a block action before a promised use of its cell");
  const int32_t before = height(cell, tick + 1);
  changes_[cell].push_back(Change{tick, before + delta});
  last_use_[cell] = tick;
}

void Reservations::extend_quiet_from(int64_t time) { quiet_from_ = std::max(quiet_from_, time); }

void Reservations::forget_before(int64_t time) {
  for (int32_t c = 0; c < grid_.cells(); ++c) {
    auto& s = stays_[c];
    auto sit = std::lower_bound(s.begin(), s.end(), time,
                                [](const Stay& a, int64_t t) { return a.time < t; });
    s.erase(s.begin(), sit);
    // Keep the change at time - 2 or later: acted_around() looks one tick back.
    auto& ch = changes_[c];
    size_t k = 0;
    while (k < ch.size() && ch[k].tick < time - 2) base_[c] = ch[k++].height_after;
    ch.erase(ch.begin(), ch.begin() + static_cast<std::ptrdiff_t>(k));
  }
}

}  // namespace termes::coordinator

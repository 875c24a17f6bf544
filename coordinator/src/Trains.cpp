#include <algorithm>
#include <limits>

#include "termes/coordinator/Coordinator.hpp"

namespace termes::coordinator {

namespace {
// Ticks between two blocks of a train: the robot for the next block steps
// onto the one just placed (or off the one it frees), then acts.
constexpr int64_t kTrainSpacing = 2;
// A bound that turns off plan_trip's fallback to the quiet grid, which
// cannot keep a promised tick anyway.
constexpr int64_t kNoEnd = std::numeric_limits<int64_t>::max() - 1;
}  // namespace

std::vector<int32_t> Coordinator::chain_from(int32_t task, size_t most) const {
  // Tasks of `chain` that `s` waits for: the DAG has an edge from every
  // block a trip stands on or walks over, not only from the one before.
  auto edges_from = [&](const std::vector<int32_t>& chain, int32_t s) {
    int32_t n = 0;
    for (int32_t c : chain) {
      const auto succ = graph_.successors_of(c);
      n += static_cast<int32_t>(std::count(succ.begin(), succ.end(), s));
    }
    return n;
  };
  std::vector<int32_t> chain;
  auto single = [&](int32_t t) {
    return graph_.tasks[t].trip_count == 1 && tasks_[t].next_trip == 0;
  };
  if (!single(task)) return chain;
  chain.push_back(task);
  while (chain.size() < most) {
    const planner::Trip& last = graph_.trips[graph_.tasks[chain.back()].first_trip];
    int32_t next = -1;
    for (int32_t s : graph_.successors_of(chain.back())) {
      // Only the chain's own last block keeps it waiting, and its block
      // stands on that one (adds) or is the one that one stood on (removes).
      if (!single(s) || tasks_[s].waiting_for != edges_from(chain, s)) continue;
      const planner::Trip& t = graph_.trips[graph_.tasks[s].first_trip];
      if (t.op != last.op) continue;
      if (t.op == Op::Add ? t.stand == last.cell : t.cell == last.stand) {
        next = s;
        break;
      }
    }
    if (next < 0) break;
    chain.push_back(next);
  }
  return chain;
}

bool Coordinator::try_train(int32_t robot, int32_t task, const PlannedTrip& trip) {
  // The crew: `robot`, robots free now with nothing to do, and robots out
  // on a trip whose task is all planned, back soon; the soonest back first.
  struct Member {
    int64_t from;
    int32_t robot;
  };
  std::vector<Member> crew{{now_, robot}};
  for (int32_t k = 0; k < robots_ever(); ++k) {
    const Robot& r = robots_[k];
    if (k != robot && r.active && !r.leaving && r.task < 0 && r.parked_on == kNobody && !r.next &&
        r.free_from <= now_ + options_.train_horizon)
      crew.push_back({std::max(now_, r.free_from), k});
  }
  if (crew.size() < static_cast<size_t>(options_.train_min)) return false;
  if (train_tried_at_ == now_) return false;  // one try per tick bounds a tick's cost
  std::stable_sort(crew.begin(), crew.end(),
                   [](const Member& a, const Member& b) { return a.from < b.from; });
  const std::vector<int32_t> chain =
      chain_from(task, std::min(crew.size(), static_cast<size_t>(options_.train_max)));
  const size_t m = chain.size();
  if (m >= static_cast<size_t>(options_.train_min)) train_tried_at_ = now_;
  if (m < static_cast<size_t>(options_.train_min)) return false;
  // The deepest robot in the lane goes up first, and the soonest back
  // takes it: building, the one for the last block, whose block stands on
  // all the others; taking down, the one for the first, which then steps on
  // into the dead end to free the cell it stood on for the next.
  const bool adds = graph_.trips[graph_.tasks[task].first_trip].op == Op::Add;
  auto depth = [&](size_t i) { return adds ? m - 1 - i : i; };  // 0: the deepest
  std::vector<TripRequest> reqs;
  for (size_t i = 0; i < m; ++i) {
    const planner::Trip& t = graph_.trips[graph_.tasks[chain[i]].first_trip];
    const Member& c = crew[depth(i)];
    reqs.push_back(TripRequest{c.robot, t.op, t.cell, c.from});
  }
  // What one trip at a time would give, each as early as it can be, by the
  // same robots: the train must bring the chain's last block sooner, with
  // the robots back no later in sum.
  // All in the table itself, and taken back: a copy of it per try cost
  // more than the searches on disney_hall with 32 robots.
  int64_t seq_last = 0, seq_ends = 0;
  {
    std::vector<std::pair<TripRequest, int64_t>> done;  // and the action's tick
    bool planned = true;
    for (size_t i = 0; i < m && planned; ++i) {
      TripRequest q = reqs[i];
      q.robot = crew[i].robot;
      q.earliest = crew[i].from;
      // The first is `robot`'s own trip, planned on this very table.
      auto t = i == 0 ? std::optional<PlannedTrip>(trip)
                      : plan_trip(table_, q, options_.convoy_max_expansions, kNoEnd);
      planned = t.has_value();
      if (!planned) break;
      if (i > 0) stats_.expansions += t->expansions;
      reserve_trip(table_, q.robot, *t, q.earliest);
      done.emplace_back(q, t->action_tick);
      seq_last = t->action_tick;
      seq_ends += t->end;
    }
    for (size_t i = done.size(); i-- > 0;) {
      table_.release(done[i].first.robot, done[i].first.earliest);
      table_.withdraw_last_action(done[i].first.cell, done[i].second);
    }
    if (!planned) return false;
  }
  // The first block no sooner than on its own trip, which already waits
  // for whatever is in the way; a little later is worth it if the rest then
  // follow two ticks apart.
  const int64_t first = trip.action_tick;
  for (int64_t a1 = first; a1 <= first + options_.train_wait; a1 += kTrainSpacing) {
    bool valid = true;
    // Each block after the last use of its cell, and after its robot is
    // back from its current trip (the holds below are released from then).
    for (size_t i = 0; i < m && valid; ++i) {
      const int64_t tick = a1 + kTrainSpacing * static_cast<int64_t>(i);
      valid = tick > table_.last_use(reqs[i].cell) && tick > reqs[i].earliest;
    }
    if (!valid) continue;
    // The train's last block must come sooner than one at a time.
    if (a1 + kTrainSpacing * static_cast<int64_t>(m - 1) >= seq_last) break;
    for (size_t i = 0; i < m; ++i) {
      reqs[i].act_at = a1 + kTrainSpacing * static_cast<int64_t>(i);
      table_.reserve_action(reqs[i].cell, reqs[i].act_at, reqs[i].op == Op::Add ? 1 : -1);
    }
    // Each robot's cell to act from, the plan's, is held for it at its tick
    // and the tick after, so the trips planned before its own leave it
    // free; then each trip is planned around the ones whose robots must be
    // ahead of it.
    bool ok = true;
    for (size_t i = 0; i < m && ok; ++i) {
      const int32_t stand = graph_.trips[graph_.tasks[chain[i]].first_trip].stand;
      if (stand == kReservoir) continue;
      for (int64_t t = reqs[i].act_at; t <= reqs[i].act_at + 1 && ok; ++t) {
        ok = table_.occupant(stand, t) == kNobody;
        if (ok) table_.reserve_position(reqs[i].robot, stand, t);
      }
    }
    // The trips in the order their blocks come, each planned around the
    // ones acting before it. The trip planner waits in the reservoir as long
    // as it can, so a trip planned first arrives just in time: were it the
    // deepest robot's, the robots acting before it, who must be in the lane
    // behind it by then, could not get in (Eiffel, searched tree, 8 robots:
    // 1431 ticks against 1438, and 1386 with train_wait 10 against 1419).
    std::vector<PlannedTrip> trips(m);
    int64_t ends = 0;
    for (size_t i = 0; i < m && ok; ++i) {
      table_.release(reqs[i].robot, reqs[i].earliest);
      auto t = plan_trip(table_, reqs[i], options_.convoy_max_expansions, kNoEnd);
      stats_.expansions += t ? t->expansions : 0;
      ok = t && t->action_tick == reqs[i].act_at;
      if (!ok) break;
      reserve_trip(table_, reqs[i].robot, *t, reqs[i].earliest, kNobody, true);
      ends += t->end;
      trips[i] = std::move(*t);
    }
    if (!ok || ends > seq_ends || table_.first_stranding(now_)) {
      // Take the try back: the walks and holds, then the blocks, last first.
      for (size_t i = 0; i < m; ++i) table_.release(reqs[i].robot, reqs[i].earliest);
      for (size_t i = m; i-- > 0;) table_.withdraw_last_action(reqs[i].cell, reqs[i].act_at);
      continue;
    }
    // The chain's later tasks are promised before their predecessors, so
    // that none of them goes back into the ready set.
    for (size_t i = m; i-- > 0;) {
      const int32_t k = reqs[i].robot;
      if (robots_[k].free_from <= now_) {
        record(k, chain[i], trips[i]);
      } else {
        robots_[k].next = Pending{chain[i], graph_.tasks[chain[i]].first_trip, trips[i]};
        promise(chain[i], trips[i]);
      }
    }
    stats_.trains++;
    stats_.train_trips += static_cast<int64_t>(m);
    return true;
  }
  return false;
}

}  // namespace termes::coordinator

#include "termes/world_node/WorldNode.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/PlanFile.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/dds/Convert.hpp"
#include "termes/dds/Participant.hpp"
#include "termes/dds/RobotRoster.hpp"
#include "termes/planner/Workspace.hpp"
#include "termes/sim/WorldModel.hpp"
#include "termes/world_node/WorldStateFile.hpp"

namespace termes::world_node {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace wire = dds::wire;

/// A test hook that loses, on the way to the world only, the last sample a
/// coordinator wrote before it died: with TERMES_TEST_LOSE_DYING_ASSIGNMENT=1
/// in its environment, when the coordinator of a pending tick is gone with
/// assignments of it missing, the world forgets the one it received last,
/// as if a kill mid-write had let the robot's agent have it and not the
/// world (tests/dds/test_fleet.cpp). A reliable topic offers no way to lose
/// exactly that sample.
constexpr const char* kLoseDyingAssignmentVariable = "TERMES_TEST_LOSE_DYING_ASSIGNMENT";
bool lose_dying_assignment_from_environment() {
  const char* v = std::getenv(kLoseDyingAssignmentVariable);
  return v != nullptr && std::string_view(v) == "1";
}

/// The assignments of one tick the world has seen, and how many it expects.
struct PendingTick {
  int64_t tick = 0;
  int32_t expected = 0;
  std::map<int32_t, dds::Assignment> assigned;  // by robot
  dds::WriterKey writer{};
  int32_t last_robot = -1;  // whose assignment came last
  Clock::time_point first_seen, last_seen;
  bool orphaned = false;  // its coordinator is gone
};

class WorldNode {
 public:
  WorldNode(const WorldOptions& options, WorldStart start)
      : options_(options),
        target_(std::move(start.target)),
        model_(start.start),
        changes_(static_cast<size_t>(model_.grid().cells()), 0),
        participant_(dds::participant_options(options.node, "termes world")),
        assignment_events_(wakeup_),
        result_events_(wakeup_),
        state_events_(wakeup_),
        roster_("world", options.silence),
        worlds_(participant_.writer<wire::WorldState_>()),
        assignments_(participant_.reader<wire::Assignment_>(&assignment_events_)),
        results_(participant_.reader<wire::ActionResult_>(&result_events_)),
        states_(participant_.reader<wire::RobotState_>(&state_events_)),
        journal_path_(options.state_file.empty() ? "" : options.state_file + ".journal") {}

  /// A fresh world starts a fresh journal.
  void start_journal() {
    if (!journal_path_.empty()) std::filesystem::remove(journal_path_);
  }

  /// Starts from the saved state instead of the input's start heights.
  void restore(const WorldStateFile& saved) {
    if (grid_of(saved.heights).rows != model_.grid().rows ||
        grid_of(saved.heights).cols != model_.grid().cols)
      throw InputError(
          options_.state_file,
          fmt::format("a {}x{} world; the input's workspace is {}x{}", saved.heights.rows(),
                      saved.heights.cols(), model_.grid().rows, model_.grid().cols));
    model_ = sim::WorldModel(saved.heights);
    tick_ = saved.tick;
    version_ = saved.version;
    rejected_ = saved.rejected;
    if (saved.changes.size() == changes_.size()) changes_ = saved.changes;
    // The journal may hold lines of a tick this state does not include (the
    // world died between appending them and saving); they never happened.
    // The wire's world state names the last change whenever version > 0.
    last_change_ = saved.last_change;
    if (version_ > 0 && !last_change_)
      fmt::print(stderr,
                 "termes world: {} does not say which block changed last; peers will refuse the "
                 "world state until the next change\n",
                 options_.state_file);
    journal_bytes_ = saved.journal_bytes;

    if (!journal_path_.empty() && std::filesystem::exists(journal_path_)) {
      const auto size = std::filesystem::file_size(journal_path_);
      if (size > journal_bytes_) {
        std::filesystem::resize_file(journal_path_, journal_bytes_);
        fmt::print(stderr, "termes world: cut {} uncommitted bytes off the journal\n",
                   size - journal_bytes_);
      } else if (size < journal_bytes_) {
        fmt::print(stderr, "termes world: the journal is {} bytes short of the state's {}\n",
                   journal_bytes_ - size, journal_bytes_);
      }
    }
    for (const dds::WorldRobot& r : saved.robots) {
      if (r.cell >= 0 && !model_.place_robot(r.robot, r.cell, r.carrying))
        throw InputError(options_.state_file,
                         fmt::format("robot {} cannot stand where it is saved", r.robot));
      settled_[r.robot] = r.sequence;
    }
    fmt::print(stderr, "termes world: resumed from {} at tick {}, version {}\n",
               options_.state_file, tick_, version_);
  }

  ~WorldNode() { participant_.close(); }  // before the listener members die
  WorldNode(const WorldNode&) = delete;
  WorldNode& operator=(const WorldNode&) = delete;

  int run() {
    const dds::RunBound bound(options_.node.max_seconds);
    publish();
    fmt::print(stderr, "termes world: {}x{} world up on domain {}, tick {}\n", model_.grid().rows,
               model_.grid().cols, options_.node.domain, tick_);
    while (!dds::stop_requested() && !bound.expired()) {
      wakeup_.wait_for(50ms);
      bool changed = track_robots();
      changed |= take_assignments();
      take_results();
      for (const auto& w : assignment_events_.take_unmatched())
        for (auto& [t, p] : pending_)
          if (p.writer == w && !p.orphaned) {
            p.orphaned = true;
            if (static_cast<int32_t>(p.assigned.size()) >= p.expected) continue;
            if (lose_dying_assignment_ && p.assigned.erase(p.last_robot))
              fmt::print(stderr,
                         "termes world: {}=1: forgetting robot {}'s assignment of tick {}, the "
                         "last its dead coordinator sent\n",
                         kLoseDyingAssignmentVariable, p.last_robot, t);
            fmt::print(stderr,
                       "termes world: the coordinator of tick {} is gone after {} of its {} "
                       "assignments; settling those\n",
                       t, p.assigned.size(), p.expected);
          }
      while (settle_one()) changed = true;
      if (changed) publish();
      report_long_wait();
    }
    const bool reached = model_.heights() == target_;
    fmt::print(
        "world: tick={} version={} operations={} rejected={} robots_on_grid={} target={} "
        "failed={} blocked={} untaken={} redelivered={}\n",
        tick_, version_, model_.operations(), rejected_, model_.robots_on_grid().size(),
        reached ? "reached" : "not-reached", failed_, blocked_, untaken_, redelivered_);
    std::fflush(stdout);
    return 0;
  }

 private:
  /// Robots that appeared or vanished; a vanished robot not acting in a
  /// pending tick leaves the grid now, one that is leaves when it settles.
  bool track_robots() {
    bool changed = false;
    for (const auto& c : roster_.update(states_, state_events_, model_.grid())) {
      if (c.appeared) {
        if (lost_at_.erase(c.robot))
          fmt::print(stderr, "termes world: robot {} is back\n", c.robot);
        continue;
      }
      lost_at_[c.robot] = Clock::now();
      fmt::print(stderr, "termes world: robot {} vanished ({}; last heard {:.3f} s before)\n",
                 c.robot, c.why, c.silent_seconds);
      if (!acting(c.robot)) changed |= drop(c.robot);
    }
    // Robots restored on the grid from a saved state that never speak up.
    if (Clock::now() - started_ > options_.silence) {
      for (const auto& [robot, cell] : model_.robots_on_grid()) {
        if (roster_.find(robot) || acting(robot)) continue;
        fmt::print(stderr, "termes world: robot {} was never heard from\n", robot);
        changed |= drop(robot);
      }
    }
    return changed;
  }

  bool acting(int32_t robot) const {
    for (const auto& [t, p] : pending_)
      if (p.assigned.count(robot)) return true;
    return false;
  }

  /// Takes a vanished robot off the grid; its block, if any, is lost.
  bool drop(int32_t robot) {
    const int32_t cell = model_.cell_of(robot);
    settled_.erase(robot);
    if (cell == sim::WorldModel::kOffGrid) return false;
    const Grid& g = model_.grid();
    fmt::print(stderr, "termes world: robot {} removed from ({}, {}){}\n", robot, g.row(cell),
               g.col(cell), model_.carrying(robot) ? " with the block it carried" : "");
    journal(fmt::format("{} {} 0 drop {} {} {} {}\n", tick_, robot, g.row(cell), g.col(cell),
                        model_.carrying(robot) ? 1 : 0, dds::wall_ns() / 1000000));
    model_.remove_robot(robot);
    return true;
  }

  bool vanished(int32_t robot, const PendingTick& p, Clock::time_point now) const {
    if (roster_.alive(robot)) return false;
    // Lost since this tick was assigned; or never heard of at all, or lost
    // before it was assigned again (the coordinator heard it come back
    // first: a restarted agent), for a whole silence period.
    if (lost_since(robot, p.first_seen)) return true;
    return now - p.first_seen > options_.silence;
  }

  /// Known, not alive, and lost at `since` or later.
  bool lost_since(int32_t robot, Clock::time_point since) const {
    const auto lost = lost_at_.find(robot);
    return roster_.find(robot) != nullptr && !roster_.alive(robot) && lost != lost_at_.end() &&
           lost->second >= since;
  }

  /// A robot of an orphaned tick that is alive and, a silence after the
  /// tick's last assignment came, still says it never took `a`: the dead
  /// coordinator's send reached the world and not the robot, and nobody
  /// will send it again (the next coordinator waits for this tick to
  /// settle). The tick goes on without the action; the robot stays put, and
  /// refuses the assignment should it come after all (the tick is settled).
  bool never_took(int32_t robot, const dds::Assignment& a, const PendingTick& p,
                  Clock::time_point now) const {
    if (!p.orphaned || now - p.last_seen <= options_.silence) return false;
    const auto* e = roster_.find(robot);
    return e != nullptr && e->alive &&
           dds::acknowledgement(e->status, a.sequence) == dds::Acknowledgement::None;
  }

  bool take_assignments() {
    bool changed = false;
    const auto now = Clock::now();
    for (const auto& t : assignments_.take_with_info()) {
      if (!t.valid()) continue;
      const auto a = dds::from_wire(t.sample, model_.grid());
      if (!a) {
        refused(a.error());
        continue;
      }
      if (a->tick < tick_) {  // settled already: a re-delivery
        ++redelivered_;
        continue;
      }
      if (const auto it = settled_.find(a->robot);
          it != settled_.end() && a->sequence <= it->second) {
        ++redelivered_;
        continue;
      }
      PendingTick& p = pending_[a->tick];
      if (p.assigned.empty()) {
        p.tick = a->tick;
        p.first_seen = now;
        if (a->tick == tick_) changed = true;  // pending becomes non-zero
      }
      p.expected = std::max(p.expected, a->tick_robots);
      p.writer = dds::writer_key(t.info.publication_handle);
      p.last_seen = now;
      p.last_robot = a->robot;
      auto [it, fresh] = p.assigned.try_emplace(a->robot, *a);
      if (!fresh && it->second.sequence != a->sequence) {
        fmt::print(stderr,
                   "termes world: robot {} has assignments {} and {} for tick {}; keeping the "
                   "later\n",
                   a->robot, it->second.sequence, a->sequence, a->tick);
        if (a->sequence > it->second.sequence) it->second = *a;
      }
    }
    // A later tick's assignments while an earlier one is short: the earlier
    // one's coordinator died while publishing it.
    if (pending_.size() > 1) {
      for (auto& [t, p] : pending_)
        if (t != pending_.rbegin()->first) p.orphaned = true;
    }
    return changed;
  }

  void take_results() {
    for (const auto& m : results_.take()) {
      const auto r = dds::from_wire(m, model_.grid());
      if (!r) {
        refused(r.error());
        continue;
      }
      if (const auto it = settled_.find(r->robot);
          it != settled_.end() && r->sequence <= it->second) {
        ++redelivered_;  // a duplicate of a settled result
        continue;
      }
      results_seen_[{r->robot, r->sequence}] = *r;  // a duplicate overwrites itself
    }
  }

  /// How long a pending tick may wait before report_long_wait() says what
  /// for: ten times the median of the recent ticks (robots' speeds differ
  /// by deployment: --time-scale), or a minute before there are enough; and
  /// never less than the silence after which a robot counts as lost, the
  /// wait a robot dying mid-tick causes.
  Clock::duration long_wait() const {
    if (recent_ticks_.size() < 8) return 60s;
    std::vector<Clock::duration> d(recent_ticks_.begin(), recent_ticks_.end());
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    return std::max<Clock::duration>(options_.silence, 10 * d[d.size() / 2]);
  }

  /// Once a second, while the earliest pending tick has waited unusually
  /// long: which assignments it lacks, and which robots have not answered
  /// (with what their state says), so a stuck build names its cause.
  void report_long_wait() {
    if (pending_.empty()) return;
    const PendingTick& p = pending_.begin()->second;
    const auto now = Clock::now();
    if (now - last_wait_report_ < 1s)
      return;  // before the median, which every loop turn would sort
    const auto usual = long_wait();
    if (now - p.first_seen < usual) return;
    last_wait_report_ = now;
    std::string waits;
    if (static_cast<int32_t>(p.assigned.size()) < p.expected && !p.orphaned)
      waits +=
          fmt::format("; {} of its {} assignments", p.expected - p.assigned.size(), p.expected);
    for (const auto& [robot, a] : p.assigned) {
      if (results_seen_.count({robot, a.sequence})) continue;
      const auto* e = roster_.find(robot);
      waits += fmt::format("; robot {}'s result for assignment {} ({}", robot, a.sequence,
                           !e         ? "never heard from"
                           : e->alive ? "alive"
                                      : "lost");
      if (e)
        waits += fmt::format(", its state says it last executed {} and {}", e->status.sequence,
                             e->status.executing ? fmt::format("has taken {}", e->status.executing)
                                                 : std::string("has taken nothing since"));
      waits += ")";
    }
    fmt::print(stderr, "termes world: tick {} has waited {:.1f} s (over {:.1f} s is unusual){}\n",
               p.tick, std::chrono::duration<double>(now - p.first_seen).count(),
               std::chrono::duration<double>(usual).count(), waits.empty() ? "; nothing" : waits);
  }

  /// Settles the earliest pending tick if everything it waits for is in.
  bool settle_one() {
    if (pending_.empty()) return false;
    PendingTick& p = pending_.begin()->second;
    const auto now = Clock::now();
    const bool complete = static_cast<int32_t>(p.assigned.size()) >= p.expected || p.orphaned ||
                          now - p.last_seen > options_.orphan_timeout;
    if (!complete) return false;
    for (const auto& [robot, a] : p.assigned)
      if (!results_seen_.count({robot, a.sequence}) && !vanished(robot, p, now) &&
          !never_took(robot, a, p, now))
        return false;

    const int64_t t = p.tick;
    std::vector<ScheduleEvent> events;
    std::vector<int32_t> gone;
    std::vector<int32_t> refused;  // robots that failed their action: they stay
    for (const auto& [robot, a] : p.assigned) {
      const auto it = results_seen_.find({robot, a.sequence});
      if (it == results_seen_.end() && never_took(robot, a, p, now)) {
        ++untaken_;
        if (a.action) refused.push_back(robot);  // it did not leave its cell either
        fmt::print(stderr,
                   "termes world: tick {}: robot {} never took assignment {} from its dead "
                   "coordinator; nothing applied for it\n",
                   t, robot, a.sequence);
        continue;
      }
      if (it == results_seen_.end()) {
        fmt::print(stderr,
                   "termes world: tick {}: robot {} vanished before it reported; its "
                   "action is not applied\n",
                   t, robot);
        // Off the grid before the tick is judged: a robot that was to follow
        // it into its cell may (it would collide with a robot that is gone).
        drop(robot);

      } else if (it->second.status == dds::ActionStatus::Failed) {
        ++failed_;
        if (a.action) refused.push_back(robot);
        fmt::print(stderr,
                   "termes world: tick {}: robot {} failed assignment {}; nothing applied "
                   "for it\n",
                   t, robot, a.sequence);
      } else if (a.action) {
        events.push_back({t, robot, *a.action, a.cell, a.carry});
      }
      // Gone: it never answered, or it answered and then its state was lost
      // (not one that answered before the world heard it was back).
      if (it == results_seen_.end() || lost_since(robot, p.first_seen)) gone.push_back(robot);
    }
    // A tick its dead coordinator sent only part of may lack assignments
    // that the world never got: their robots, as far as the world knows,
    // stayed where they were, like the ones that failed.
    if (static_cast<int32_t>(p.assigned.size()) < p.expected)
      for (const auto& [robot, cell] : model_.robots_on_grid())
        if (!p.assigned.count(robot)) refused.push_back(robot);
    // A robot that failed to leave its cell still stands there, so one that
    // was to follow it in did not get there either, whatever its agent says
    // (it takes the world's account next). Applying the tick whole would
    // reject it, and a robot's failure is not a coordinator's bug.
    for (const int32_t robot : model_.blocked_arrivals(events, refused)) {
      const auto e = std::find_if(events.begin(), events.end(),
                                  [&](const ScheduleEvent& x) { return x.robot == robot; });
      fmt::print(stderr,
                 "termes world: tick {}: robot {}'s {} onto ({}, {}) is not applied: the robot "
                 "there did not leave\n",
                 t, robot, action_name(e->action), model_.grid().row(e->cell),
                 model_.grid().col(e->cell));
      events.erase(e);
      ++blocked_;
    }
    if (const auto v = model_.apply_tick(t, events)) {
      ++rejected_;
      fmt::print(stderr,
                 "termes world: REJECTED tick {} robot {}: {}: {} (nothing of tick {} applied; "
                 "{} rejected so far)\n",
                 t, v->robot, sim::rule_name(v->rule), v->detail, t, rejected_);
    } else {
      const Grid& g = model_.grid();
      const int64_t wall_ms = dds::wall_ns() / 1000000;
      for (const ScheduleEvent& e : events) {
        const uint64_t seq = p.assigned.at(e.robot).sequence;
        journal(fmt::format("{} {} {} {} {} {} {} {}\n", t, e.robot, seq, action_name(e.action),
                            e.cell < 0 ? -1 : g.row(e.cell), e.cell < 0 ? -1 : g.col(e.cell),
                            e.carry ? 1 : 0, wall_ms));
      }
      for (const ScheduleEvent& e : events) {
        if (e.action != RobotAction::Place && e.action != RobotAction::Remove) continue;
        ++version_;
        ++changes_[static_cast<size_t>(e.cell)];
        last_change_ = dds::WorldChange{e.robot, e.cell, e.action == RobotAction::Place ? 1 : -1};
      }
    }
    for (const auto& [robot, a] : p.assigned) {
      settled_[robot] = std::max(settled_[robot], a.sequence);
      for (auto it = results_seen_.lower_bound({robot, 0});
           it != results_seen_.end() && it->first.first == robot && it->first.second <= a.sequence;)
        it = results_seen_.erase(it);
    }
    for (int32_t robot : gone) drop(robot);
    recent_ticks_.push_back(now - p.first_seen);
    if (recent_ticks_.size() > 32) recent_ticks_.pop_front();
    pending_.erase(pending_.begin());
    tick_ = t + 1;
    return true;
  }

  dds::WorldSnapshot snapshot() const {
    dds::WorldSnapshot w;
    w.world = options_.world_id;
    w.version = version_;
    w.heights = model_.heights();
    if (version_ > 0) w.last_change = last_change_;
    w.tick = tick_;
    w.rejected = rejected_;
    const auto p = pending_.find(tick_);
    w.pending = p == pending_.end() ? 0 : static_cast<int32_t>(p->second.assigned.size());
    w.changes = changes_;
    std::set<int32_t> ids;
    for (const auto& [robot, seq] : settled_) ids.insert(robot);
    for (const auto& [robot, cell] : model_.robots_on_grid()) ids.insert(robot);
    for (int32_t robot : ids) {
      const auto s = settled_.find(robot);
      w.robots.push_back({robot, model_.cell_of(robot), model_.carrying(robot),
                          s == settled_.end() ? 0 : s->second});
    }
    return w;
  }

  /// One line for the journal, written before the state that includes it.
  void journal(const std::string& line) {
    if (!journal_path_.empty()) unsaved_ += line;
  }

  /// Appends the unsaved journal lines and flushes them to the disk.
  void flush_journal() {
    if (unsaved_.empty()) return;
    const int fd = ::open(journal_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0) throw InputError(journal_path_, std::strerror(errno));
    size_t done = 0;
    while (done < unsaved_.size()) {
      const ssize_t n = ::write(fd, unsaved_.data() + done, unsaved_.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        const std::string why = std::strerror(errno);
        ::close(fd);
        throw InputError(journal_path_, why);
      }
      done += static_cast<size_t>(n);
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0) throw InputError(journal_path_, std::strerror(errno));
    journal_bytes_ += unsaved_.size();
    unsaved_.clear();
  }

  void publish() {
    const dds::WorldSnapshot w = snapshot();
    if (!options_.state_file.empty()) {
      try {
        flush_journal();
        save_world_state({w.heights, w.tick, w.version, w.rejected, w.robots, w.changes,
                          journal_bytes_, w.last_change},
                         options_.state_file);
      } catch (const InputError& e) {
        fmt::print(stderr, "termes world: cannot save the state: {}\n", e.what());
      }
    }
    if (!worlds_.write(dds::to_wire(w)))
      fmt::print(stderr, "termes world: Fast DDS refused the world state of tick {}\n", tick_);
  }

  void refused(const std::string& why) {
    if (refused_++ < 20) fmt::print(stderr, "termes world: refused a sample: {}\n", why);
  }

  WorldOptions options_;
  HeightMap target_;
  sim::WorldModel model_;
  std::vector<uint32_t> changes_;  // per cell: blocks placed or removed since version 0
  int64_t tick_ = 0;
  uint64_t version_ = 0;
  uint64_t rejected_ = 0;
  std::optional<dds::WorldChange> last_change_;
  std::map<int32_t, uint64_t> settled_;           // robot -> last settled sequence
  std::map<int32_t, Clock::time_point> lost_at_;  // robots lost, since when

  std::map<int64_t, PendingTick> pending_;
  std::map<std::pair<int32_t, uint64_t>, dds::ActionResult> results_seen_;
  dds::Participant participant_;
  dds::Wakeup wakeup_;
  dds::ReaderEvents assignment_events_;
  dds::ReaderEvents result_events_;
  dds::ReaderEvents state_events_;
  dds::RobotRoster roster_;
  dds::Writer<wire::WorldState_> worlds_;
  dds::Reader<wire::Assignment_> assignments_;
  dds::Reader<wire::ActionResult_> results_;
  dds::Reader<wire::RobotState_> states_;
  uint64_t refused_ = 0;
  const bool lose_dying_assignment_ = lose_dying_assignment_from_environment();  // test hook
  Clock::time_point started_ = Clock::now();
  // Every applied action and every robot taken off the grid, one line
  // each: "tick robot sequence action row col carry wall_ms" (action
  // "drop" for a robot removed), in STATE.journal.
  std::string journal_path_;
  std::string unsaved_;
  uint64_t journal_bytes_ = 0;
  uint64_t failed_ = 0;       // actions the robots reported failed
  uint64_t blocked_ = 0;      // arrivals not applied: the robot there failed
  uint64_t untaken_ = 0;      // assignments of dead coordinators their robots never took
  uint64_t redelivered_ = 0;  // assignments and results ignored as already settled
  std::deque<Clock::duration> recent_ticks_;  // how long the last ticks waited to settle
  Clock::time_point last_wait_report_{};
};

}  // namespace

WorldStart world_start(const std::string& input) {
  if (is_plan_file(input)) {
    const Plan plan = read_plan(input);
    return {plan.start(), plan.target()};
  }
  const planner::Workspace ws = planner::compute_workspace(read_structure(input));
  return {HeightMap::Zero(ws.target.rows(), ws.target.cols()), ws.target};
}

int run_world(const WorldOptions& options) {
  dds::install_stop_handlers();
  dds::route_fastdds_log_to_stderr();
  try {
    WorldStart start = world_start(options.input);
    std::optional<WorldStateFile> saved;
    if (!options.state_file.empty() && std::filesystem::exists(options.state_file))
      saved = load_world_state(options.state_file);
    WorldNode node(options, std::move(start));
    if (saved)
      node.restore(*saved);
    else
      node.start_journal();
    return node.run();
  } catch (const InputError& e) {
    fmt::print(stderr, "termes world: error: {}\n", e.what());
    return 2;
  } catch (const dds::DdsError& e) {
    fmt::print(stderr, "termes world: {}\n", e.what());
    return 3;
  }
}

}  // namespace termes::world_node

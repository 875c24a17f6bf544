#include "termes/robot_agent/Agent.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "termes/core/Limits.hpp"
#include "termes/dds/Convert.hpp"
#include "termes/dds/Participant.hpp"
#include "termes/robot_agent/SimulatedDriver.hpp"

namespace termes::robot_agent {
namespace {

using namespace std::chrono_literals;
namespace wire = dds::wire;

/// Results a robot keeps to answer re-deliveries of old assignments.
constexpr size_t kRecentResults = 16;
/// How long a robot waits for the world's heights of its tick before it
/// acts on the latest it has.
constexpr auto kWorldWait = 2s;

/// The latest world state, shared by the robots' threads.
struct SharedWorld {
  std::mutex mutex;
  std::condition_variable changed;
  std::optional<dds::WorldSnapshot> latest;
};

/// One robot of the agent: its driver, its mailbox and what it reports.
struct Robot {
  int32_t id = 0;
  std::unique_ptr<RobotDriver> driver;
  std::thread thread;
  std::mutex mutex;
  std::condition_variable wake;
  std::optional<dds::Assignment> next;  ///< the assignment to execute next
  uint64_t executing = 0;               ///< sequence being executed; 0 = none
  dds::RobotStatus status;
  std::map<uint64_t, dds::ActionResult> recent;
  int64_t last_tick = -1;    ///< the world tick of the last assignment it answered
  bool world_knows = false;  ///< a world state has listed this robot
};

/// How often a robot says again how its last action ended while the world
/// has not settled that tick (a restarted world has forgotten the result).
constexpr auto kResendPeriod = 500ms;

/// A test hook that makes one assignment lost for real: with
/// TERMES_TEST_DROP_ASSIGNMENT=N in its environment, an agent throws away
/// the N-th new assignment its robots receive, unacknowledged, as if the
/// network had lost it (tests/faults/lost_assignment.sh; a reliable topic
/// offers no way to lose exactly one sample). 0 or unset: none.
constexpr const char* kDropAssignmentVariable = "TERMES_TEST_DROP_ASSIGNMENT";
uint64_t drop_assignment_from_environment() {
  const char* v = std::getenv(kDropAssignmentVariable);
  if (v == nullptr || *v == '\0') return 0;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v, &end, 10);
  return end != nullptr && *end == '\0' ? n : 0;
}

/// A test hook for the assignment a dying coordinator sent that the world
/// got and the robot did not (deploy/FLEET.md): with
/// TERMES_TEST_DROP_TICKS=T, an agent throws away, unacknowledged, the first
/// copy of each of its robots' assignments for ticks T to T + 3 (a live
/// coordinator sends it again a second later). Unset: none.
constexpr const char* kDropTicksVariable = "TERMES_TEST_DROP_TICKS";
int64_t drop_ticks_from_environment() {
  const char* v = std::getenv(kDropTicksVariable);
  if (v == nullptr || *v == '\0') return -1;
  char* end = nullptr;
  const long long t = std::strtoll(v, &end, 10);
  return end != nullptr && *end == '\0' && t >= 0 ? t : -1;
}

/// What robot `r` reports: its status, with the assignment it has taken
/// and not finished (its acknowledgement). Call with r.mutex held.
dds::RobotStatus report_of(const Robot& r) {
  dds::RobotStatus s = r.status;
  const uint64_t taken = std::max(r.executing, r.next ? r.next->sequence : 0);
  s.executing = taken > s.sequence ? taken : 0;
  return s;
}

class AgentNode {
 public:
  AgentNode(const AgentOptions& options, const DriverFactory& drivers)
      : options_(options),
        participant_(dds::participant_options(options.node,
                                              fmt::format("termes agent {}..{}", options.first_id,
                                                          options.first_id + options.count - 1))),
        assignment_events_(wakeup_),
        world_events_(wakeup_),
        states_(participant_.writer<wire::RobotState_>()),
        results_(participant_.writer<wire::ActionResult_>()),
        assignments_(participant_.reader<wire::Assignment_>(&assignment_events_)),
        worlds_(participant_.reader<wire::WorldState_>(&world_events_)) {
    robots_.reserve(static_cast<size_t>(options.count));
    for (int32_t k = 0; k < options.count; ++k) {
      auto r = std::make_unique<Robot>();
      r->id = options.first_id + k;
      r->status.robot = r->id;
      r->driver = drivers(r->id);
      if (!r->driver) throw dds::DdsError(fmt::format("no driver for robot {}", r->id));
      robots_.push_back(std::move(r));
    }
    if (drop_assignment_ > 0)
      fmt::print(stderr, "termes agent: {}={}: the robots' assignment number {} will be dropped\n",
                 kDropAssignmentVariable, drop_assignment_, drop_assignment_);
  }

  ~AgentNode() {
    stop_threads();
    participant_.close();  // before the listener members die
  }

  int run() {
    const dds::RunBound bound(options_.node.max_seconds);
    for (auto& r : robots_) r->thread = std::thread([this, robot = r.get()] { work(*robot); });
    fmt::print(stderr, "termes agent: robots {}..{} up on domain {} ({})\n", options_.first_id,
               options_.first_id + options_.count - 1, options_.node.domain,
               robots_.front()->driver->describe());
    publish_states();  // the announcement
    auto last_state = std::chrono::steady_clock::now();
    while (!dds::stop_requested() && !bound.expired()) {
      wakeup_.wait_for(std::min<std::chrono::milliseconds>(options_.state_period, 50ms));
      take_worlds();
      say_if_no_world();
      resync_from_world();
      take_assignments();
      resend_unsettled();
      if (std::chrono::steady_clock::now() - last_state >= options_.state_period) {
        publish_states();
        last_state = std::chrono::steady_clock::now();
      }
    }
    stop_threads();
    fmt::print(stderr,
               "termes agent: robots {}..{} stop: executed={} stale_refused={} resent={} "
               "resynced={}\n",
               options_.first_id, options_.first_id + options_.count - 1, executed_.load(),
               stale_refused_.load(), resent_, resynced_.load());
    // Leave visibly: every reader sees the robots' instances disposed now,
    // instead of waiting for the liveliness lease.
    for (auto& r : robots_) states_.dispose(dds::to_wire(r->status, grid()));
    // Robot state is best effort: if a reader hears that this participant
    // is gone before it reads the disposal, it drops the disposal as coming
    // from an unknown writer. A moment's grace lets the data go first (seen
    // under TSan, where the reader is slow); the lease covers the rest.
    std::this_thread::sleep_for(200ms);
    return 0;
  }

 private:
  Grid grid() {
    std::lock_guard<std::mutex> lock(world_.mutex);
    return world_.latest ? grid_of(world_.latest->heights) : Grid{1, 1};
  }

  Robot* robot(int32_t id) {
    const int64_t k = int64_t{id} - options_.first_id;
    return k >= 0 && k < options_.count ? robots_[static_cast<size_t>(k)].get() : nullptr;
  }

  void take_worlds() {
    for (const auto& m : worlds_.take()) {
      auto d = dds::from_wire(m);
      if (!d) {
        refused(d.error());
        continue;
      }
      if (d->world != 0) continue;  // another build's world
      std::lock_guard<std::mutex> lock(world_.mutex);
      world_.latest = *d;  // one writer, in order: the newest is the truth
      world_.changed.notify_all();
    }
  }

  void take_assignments() {
    // Only this agent's robots' samples are kept: the topic carries every
    // robot's, and they must not crowd out ours while they wait below.
    for (auto& m : assignments_.take())
      if (robot(m.robot_id())) raw_.push_back(std::move(m));
    if (raw_.empty()) return;
    std::optional<Grid> g;
    {
      std::lock_guard<std::mutex> lock(world_.mutex);
      if (world_.latest) g = grid_of(world_.latest->heights);
    }
    if (!g) {
      // No world yet, so no grid to decode cells with: hold each robot's
      // newest assignment (the only one it would act on) until there is one.
      // A restarted agent often matches the coordinator's writer before the
      // world's, and the coordinator sends the assignment it rejoins with
      // once (again only after seconds without an answer).
      std::map<int32_t, wire::Assignment_> newest;
      for (auto& m : raw_) {
        auto [it, fresh] = newest.try_emplace(m.robot_id(), m);
        if (!fresh && m.sequence_number() >= it->second.sequence_number()) it->second = m;
      }
      raw_.clear();
      for (auto& [id, m] : newest) raw_.push_back(std::move(m));
      return;
    }
    std::vector<Robot*> acknowledge;
    for (const auto& m : std::exchange(raw_, {})) {
      Robot* r = robot(m.robot_id());
      const auto a = dds::from_wire(m, *g);
      if (!a) {
        refused(a.error());
        continue;
      }
      if (drop_assignment_ > 0 && is_new(*r, a->sequence) &&
          ++new_assignments_ == drop_assignment_) {
        fmt::print(stderr,
                   "termes agent: robot {}: dropping assignment {} (tick {}) unacknowledged, as "
                   "{}={} asks\n",
                   r->id, a->sequence, a->tick, kDropAssignmentVariable, drop_assignment_);
        continue;
      }
      if (drop_ticks_ >= 0 && a->tick >= drop_ticks_ && a->tick < drop_ticks_ + 4 &&
          is_new(*r, a->sequence) && dropped_ticks_.insert({r->id, a->tick}).second) {
        fmt::print(stderr,
                   "termes agent: robot {}: dropping assignment {} (tick {}) unacknowledged, as "
                   "{}={} asks\n",
                   r->id, a->sequence, a->tick, kDropTicksVariable, drop_ticks_);
        continue;
      }
      if (dispatch(*r, *a) &&
          std::find(acknowledge.begin(), acknowledge.end(), r) == acknowledge.end())
        acknowledge.push_back(r);
    }
    // The acknowledgement: these robots' states now name what they took.
    for (Robot* r : acknowledge) publish_state(*r, *g);
  }

  /// Whether `sequence` is an assignment robot `r` has not had yet.
  static bool is_new(Robot& r, uint64_t sequence) {
    std::lock_guard<std::mutex> lock(r.mutex);
    return sequence > r.status.sequence && sequence != r.executing &&
           (!r.next || r.next->sequence < sequence);
  }

  /// Says once if no world state has come 5 s after the start: robots
  /// act only with the world's heights, so they wait.
  void say_if_no_world() {
    if (said_no_world_ || std::chrono::steady_clock::now() - started_ < 5s) return;
    std::lock_guard<std::mutex> lock(world_.mutex);
    if (world_.latest) return;
    said_no_world_ = true;
    fmt::print(stderr,
               "termes agent: no world state after 5 s on domain {} (is termes world running?); "
               "the robots wait for it\n",
               options_.node.domain);
  }

  /// A robot takes the world's account of where it stands once the world
  /// has settled every action it took: the world is the source of truth.
  /// (A real robot would be carried off or told; the simulated one follows
  /// the world.)
  /// - A robot the world took off the grid (it was lost: a partition, a
  ///   crash) goes back to the reservoir, from where the coordinator lets it
  ///   join again; only once a world state has listed it, since the world
  ///   lists every robot on its grid.
  /// - A robot whose last action the world never applied stands where the
  ///   world has it. A coordinator killed while it wrote a tick can have
  ///   reached this agent with an assignment and not the world, which then
  ///   settled the tick without it; the restarted coordinator plans from the
  ///   world's account. Going on from its own, the robot refused every later
  ///   assignment, and the world rejected the tick in which another robot
  ///   moved into the cell it had the robot on (CI, once).
  void resync_from_world() {
    std::lock_guard<std::mutex> world_lock(world_.mutex);
    if (!world_.latest) return;
    const dds::WorldSnapshot& w = *world_.latest;
    for (auto& r : robots_) {
      std::lock_guard<std::mutex> lock(r->mutex);
      if (r->next || r->executing) continue;
      follow_world(*r, w);
    }
  }

  /// Makes robot `r`'s account of itself the world's (resync_from_world),
  /// if `w` has settled every action it took. Call with world_.mutex and
  /// r.mutex held, while the robot is idle or about to act.
  void follow_world(Robot& r, const dds::WorldSnapshot& w) {
    const auto it = std::find_if(w.robots.begin(), w.robots.end(),
                                 [&](const dds::WorldRobot& x) { return x.robot == r.id; });
    if (it != w.robots.end()) r.world_knows = true;
    if (!r.world_knows || w.tick <= r.last_tick) return;
    dds::RobotStatus& s = r.status;
    const int32_t cell = it != w.robots.end() ? it->cell : -1;
    const bool carrying = cell >= 0 && it->carrying;
    if (s.cell == cell && (cell < 0 || s.carrying == carrying)) return;
    // On the grid by the world's account only: back on it if the world
    // never settled the robot's last assignment (an exit it did not apply),
    // but not a robot that started afresh (a restarted agent), whose
    // sequence the world is ahead of.
    if (cell >= 0 && !s.on_grid() && it->sequence >= s.sequence) return;
    const Grid g = grid_of(w.heights);
    const auto name = [&](int32_t c) {
      return c < 0 ? std::string("the reservoir") : fmt::format("({}, {})", g.row(c), g.col(c));
    };
    if (cell < 0) {
      fmt::print(stderr,
                 "termes agent: robot {}: the world has taken it off the grid (at tick {}); back "
                 "in the reservoir\n",
                 r.id, w.tick);
    } else {
      fmt::print(stderr,
                 "termes agent: robot {}: the world has it on {}{}, not on {}{}, at tick {} "
                 "(settled up to assignment {}; the robot executed {}): it goes on from there\n",
                 r.id, name(cell), carrying ? " with a block" : "", name(s.cell),
                 s.carrying ? " with a block" : "", w.tick, it->sequence, s.sequence);
    }
    s.cell = cell;
    s.height = cell >= 0 ? w.heights.data()[cell] : 0;
    s.carrying = carrying;
    ++resynced_;
  }

  /// Says again how a robot's last action ended while the world has not
  /// settled that tick; the world matches results by (robot, sequence), so
  /// a copy it already has changes nothing.
  void resend_unsettled() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_resend_ < kResendPeriod) return;
    last_resend_ = now;
    int64_t world_tick = 0;
    Grid g{1, 1};
    {
      std::lock_guard<std::mutex> lock(world_.mutex);
      if (!world_.latest) return;
      world_tick = world_.latest->tick;
      g = grid_of(world_.latest->heights);
    }
    std::vector<dds::ActionResult> again;
    for (auto& r : robots_) {
      std::lock_guard<std::mutex> lock(r->mutex);
      if (r->next || r->executing || r->last_tick < 0 || world_tick > r->last_tick) continue;
      if (const auto it = r->recent.find(r->status.sequence); it != r->recent.end())
        again.push_back(it->second);
    }
    for (const auto& result : again) results_.write(dds::to_wire(result, g));
    resent_ += again.size();
  }

  /// Hands `a` to its robot. True if the robot has taken it and is to say
  /// so in its state (a new assignment, or one it has taken already and
  /// the coordinator published again, not having seen it acknowledged).
  bool dispatch(Robot& r, const dds::Assignment& a) {
    std::optional<dds::ActionResult> resend;
    bool taken = false;
    {
      std::lock_guard<std::mutex> lock(r.mutex);
      if (a.sequence <= r.status.sequence) {
        // Done already: a re-delivery (a restarted coordinator, a link
        // that came back). Never act twice; say again how it ended.
        if (const auto it = r.recent.find(a.sequence); it != r.recent.end()) resend = it->second;
      } else if (a.sequence != r.executing && (!r.next || r.next->sequence < a.sequence)) {
        r.next = a;
        r.wake.notify_one();
        taken = true;
      } else {
        taken = true;  // it has it: acknowledge it again
      }
    }
    if (resend) results_.write(dds::to_wire(*resend, grid()));
    return taken;
  }

  void work(Robot& r) {
    while (!stop_) {
      dds::Assignment a;
      dds::RobotStatus before;
      {
        std::unique_lock<std::mutex> lock(r.mutex);
        r.wake.wait_for(lock, 100ms, [&] { return r.next.has_value() || stop_.load(); });
        if (stop_) return;
        if (!r.next) continue;
        a = *r.next;
        r.next.reset();
        r.executing = a.sequence;
        before = r.status;
      }
      bool stale = false;
      DriverCommand c;
      c.robot = r.id;
      c.sequence = a.sequence;
      c.tick = a.tick;
      c.action = a.action;
      c.cell = a.cell;
      c.carry = a.carry;
      c.from_cell = before.cell;
      {
        // The heights at the start of the tick: the world publishes them
        // when it settles the tick before; wait a little for them.
        std::unique_lock<std::mutex> lock(world_.mutex);
        world_.changed.wait_for(lock, kWorldWait, [&] {
          return stop_ || (world_.latest && world_.latest->tick >= a.tick);
        });
        if (stop_) return;
        if (!world_.latest) {  // no world yet: try again later
          std::lock_guard<std::mutex> robot_lock(r.mutex);
          r.executing = 0;
          if (!r.next) r.next = a;
          continue;
        }
        // The world settled this tick without the robot: it took the robot
        // for lost. Acting on it now would act on a picture that is gone.
        stale = world_.latest->tick > a.tick;
        if (world_.latest->tick == a.tick) {
          // The start of this tick: the robot acts from where the world has
          // it (resync_from_world), even if the main loop has not looked yet.
          std::lock_guard<std::mutex> robot_lock(r.mutex);
          follow_world(r, *world_.latest);
          before = r.status;
          c.from_cell = before.cell;
        }
        const HeightMap& h = world_.latest->heights;
        c.grid = grid_of(h);
        c.heights_known = world_.latest->tick >= a.tick;
        c.from_height = before.cell >= 0 ? h.data()[before.cell] : 0;
        c.to_height = a.cell >= 0 ? h.data()[a.cell] : 0;
      }
      if (stale) {
        fmt::print(stderr,
                   "termes agent: robot {} refuses assignment {} for tick {}: the world has "
                   "settled that tick without it\n",
                   r.id, a.sequence, a.tick);
        ++stale_refused_;
      }
      const DriverOutcome outcome = stale      ? DriverOutcome::Failed
                                    : a.action ? r.driver->execute(c, stop_)
                                               : DriverOutcome::Done;
      if (!stale && a.action) ++executed_;
      if (stop_) return;  // interrupted: report nothing, a restarted agent starts afresh
      dds::ActionResult result;
      result.robot = r.id;
      result.sequence = a.sequence;
      result.status =
          outcome == DriverOutcome::Done ? dds::ActionStatus::Done : dds::ActionStatus::Failed;
      result.action = a.action;
      result.cell = a.cell;
      {
        std::lock_guard<std::mutex> lock(r.mutex);
        dds::RobotStatus& s = r.status;
        if (outcome == DriverOutcome::Done && a.action) {
          switch (*a.action) {
            case RobotAction::Enter:
              s.cell = a.cell;
              s.height = c.to_height;
              s.carrying = a.carry;
              break;
            case RobotAction::Move:
              s.cell = a.cell;
              s.height = c.to_height;
              break;
            case RobotAction::Exit:
              s.cell = -1;
              s.height = 0;
              s.carrying = false;
              break;
            case RobotAction::Place:
              if (s.on_grid()) s.carrying = false;
              break;
            case RobotAction::Remove:
              if (s.on_grid()) s.carrying = true;
              break;
          }
        }
        s.sequence = a.sequence;
        r.last_tick = a.tick;
        r.executing = 0;
        r.recent[a.sequence] = result;
        while (r.recent.size() > kRecentResults) r.recent.erase(r.recent.begin());
      }
      const Grid g = c.grid;
      results_.write(dds::to_wire(result, g));
      publish_state(r, g);
    }
  }

  /// Publishes robot `r`'s state as it stands. States are written in the
  /// order they are read (state_write_), so an older snapshot never
  /// overtakes a newer one and takes back an acknowledgement or a result.
  void publish_state(Robot& r, const Grid& g) {
    std::lock_guard<std::mutex> order(state_write_);
    dds::RobotStatus s;
    {
      std::lock_guard<std::mutex> lock(r.mutex);
      s = report_of(r);
    }
    s.stamp_ns = dds::wall_ns();
    states_.write(dds::to_wire(s, g));
  }

  void publish_states() {
    const Grid g = grid();
    for (auto& r : robots_) publish_state(*r, g);
  }

  void stop_threads() {
    stop_ = true;
    world_.changed.notify_all();
    for (auto& r : robots_) {
      r->wake.notify_all();
      if (r->thread.joinable()) r->thread.join();
    }
  }

  void refused(const std::string& why) {
    if (refused_++ < 20) fmt::print(stderr, "termes agent: refused a sample: {}\n", why);
  }

  AgentOptions options_;
  dds::Participant participant_;
  dds::Wakeup wakeup_;
  dds::ReaderEvents assignment_events_;
  dds::ReaderEvents world_events_;
  dds::Writer<wire::RobotState_> states_;
  dds::Writer<wire::ActionResult_> results_;
  dds::Reader<wire::Assignment_> assignments_;
  dds::Reader<wire::WorldState_> worlds_;
  SharedWorld world_;
  std::vector<std::unique_ptr<Robot>> robots_;
  std::vector<wire::Assignment_> raw_;  ///< this agent's robots' samples, not yet decoded
  std::mutex state_write_;              ///< held while a robot state is read and written
  const uint64_t drop_assignment_ = drop_assignment_from_environment();  ///< test hook; 0 = off
  uint64_t new_assignments_ = 0;  ///< new assignments received, for the test hook
  const int64_t drop_ticks_ = drop_ticks_from_environment();  ///< test hook; -1 = off
  std::set<std::pair<int32_t, int64_t>> dropped_ticks_;       ///< (robot, tick) dropped once
  std::atomic<bool> stop_{false};
  uint64_t refused_ = 0;
  std::atomic<uint64_t> executed_{0};       // actions the drivers carried out
  std::atomic<uint64_t> stale_refused_{0};  // assignments for ticks settled without the robot
  uint64_t resent_ = 0;                     // results said again to a world that had not settled
  std::atomic<uint64_t> resynced_{0};       // robots that took the world's account of them
  std::chrono::steady_clock::time_point last_resend_{};
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  bool said_no_world_ = false;
};

}  // namespace

DriverFactory simulated_drivers(const AgentOptions& options) {
  return [times = options.times, scale = options.time_scale](int32_t) {
    return std::make_unique<SimulatedDriver>(times, scale);
  };
}

int run_agent(const AgentOptions& options, const DriverFactory& drivers) {
  if (options.count < 1 || options.first_id < 0 ||
      int64_t{options.first_id} + options.count > limits::kMaxRobots) {
    fmt::print(stderr, "termes agent: robots {}..{} are outside [0, {})\n", options.first_id,
               int64_t{options.first_id} + options.count - 1, limits::kMaxRobots);
    return 2;
  }
  if (!(options.time_scale >= 0)) {
    fmt::print(stderr, "termes agent: --time-scale must be at least 0\n");
    return 2;
  }
  dds::install_stop_handlers();
  dds::route_fastdds_log_to_stderr();
  try {
    AgentNode node(options, drivers);
    return node.run();
  } catch (const dds::DdsError& e) {
    fmt::print(stderr, "termes agent: {}\n", e.what());
    return 3;
  }
}

}  // namespace termes::robot_agent

#include "termes/coordinator_node/CoordinatorNode.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "termes/coordinator/Build.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/PlanFile.hpp"
#include "termes/core/ScheduleFile.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/dds/Convert.hpp"
#include "termes/dds/GuardedType.hpp"
#include "termes/dds/Participant.hpp"
#include "termes/dds/RobotRoster.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/sim/CheckedPlan.hpp"
#include "termes/sim/PlanChecker.hpp"
#include "termes/sim/ScheduleChecker.hpp"

namespace termes::coordinator_node {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace wire = dds::wire;
constexpr int32_t kOffGrid = coordinator::kNobody;

/// Exit statuses (see run_coordinator).
constexpr int kExitBuilt = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 3;
constexpr int kExitUnfinished = 4;

/// How long a fresh build waits, after the first robot appears, for the
/// others.
constexpr auto kGather = 500ms;

/// How often the dashboard gets a new snapshot, at most (more often than a
/// person can follow is only work).
constexpr auto kDashboardPeriod = 100ms;

/// A failure that ends the node with an exit status and one stderr line.
struct Stop {
  int status;
  std::string message;
};

/// The plan termes sim would run: the given plan file, checked, or the
/// structure planned with `tree` (rmst by default) and checked.
Plan load_plan(const CoordinatorNodeOptions& o) {
  Plan plan;
  if (is_plan_file(o.input)) {
    plan = sim::read_checked_plan(o.input);
  } else {
    plan = sim::make_checked_plan(read_structure(o.input),
                                  {.tree = planner::tree_kind_or_throw(o.tree)});
  }
  sim::require_team_plan(plan, o.input);
  return plan;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

/// A test hook that kills the coordinator while it publishes a tick, for
/// real: with TERMES_TEST_DIE_MID_TICK=T in its environment, the
/// coordinator publishes all but the last assignment of its first tick at
/// or after world tick T that has two or more, then SIGKILLs itself (as a
/// kill landing between two writes would; tests/dds/test_fleet.cpp). Unset:
/// never.
constexpr const char* kDieMidTickVariable = "TERMES_TEST_DIE_MID_TICK";
std::optional<int64_t> die_mid_tick_from_environment() {
  const char* v = std::getenv(kDieMidTickVariable);
  if (v == nullptr || *v == '\0') return std::nullopt;
  char* end = nullptr;
  const long long t = std::strtoll(v, &end, 10);
  if (end == nullptr || *end != '\0') return std::nullopt;
  return t;
}

/// One assignment waiting for its result.
struct Outstanding {
  dds::Assignment assignment;
  ScheduleEvent event;  ///< with the build's own tick
  Clock::time_point sent;
  std::optional<dds::ActionStatus> status;
  wire::Assignment_ sample;                  ///< as published, to publish again
  Clock::time_point last_sent{};             ///< when it was last published
  std::chrono::duration<double> expected{};  ///< how long the action should take
  int32_t sends = 1;
  /// The robot's state says it has the assignment (RobotState_'s
  /// executing_sequence), as of the last look.
  bool acknowledged = false;
  bool ack_refused = false;  ///< a stale or unknown acknowledgement was logged
};

/// An assignment neither answered nor acknowledged for this long is
/// published again: it was lost on the way (e.g. to a reader matched after
/// it was written, or an agent that could not decode it yet). A robot
/// acknowledges an assignment in its state as soon as it takes it (about
/// 100 ms), whatever its --time-scale, which the coordinator does not
/// know. Agents never act twice on one sequence number and answer a repeat
/// with the result they already have, or acknowledge it again.
constexpr auto kResendAfter = std::chrono::seconds(1);
/// An acknowledged assignment is published again only when it has gone
/// unanswered for this long, or twice its action's expected (unscaled)
/// time if longer: the robot has it, and a robot that dies is noticed by
/// the liveliness of its state.
constexpr auto kResendAcknowledgedAfter = std::chrono::seconds(10);

class CoordinatorNode {
 public:
  CoordinatorNode(const CoordinatorNodeOptions& options, Plan plan)
      : options_(options),
        target_(plan.target()),
        plan_start_(plan.start()),
        plan_operations_(plan.operations()),
        plan_(std::move(plan)),
        participant_(dds::participant_options(options.node, "termes coordinator")),
        world_events_(wakeup_),
        result_events_(wakeup_),
        state_events_(wakeup_),
        presence_events_(wakeup_),
        roster_("coordinator", options.silence),
        assignments_(participant_.writer<wire::Assignment_>()),
        progress_(participant_.writer<wire::BuildProgress_>()),
        presence_(participant_.writer<wire::CoordinatorPresence_>()),
        worlds_(participant_.reader<wire::WorldState_>(&world_events_)),
        results_(participant_.reader<wire::ActionResult_>(&result_events_)),
        states_(participant_.reader<wire::RobotState_>(&state_events_)),
        presences_(participant_.reader<wire::CoordinatorPresence_>(&presence_events_)),
        created_(Clock::now()) {
    me_.instance = draw_instance();
    me_.started_ns = dds::wall_ns();
    me_.coordinator = options.coordinator_id;
    me_.pid = static_cast<int32_t>(::getpid());
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) == 0) me_.host = host;
  }
  ~CoordinatorNode() { participant_.close(); }  // before the listener members die
  CoordinatorNode(const CoordinatorNode&) = delete;
  CoordinatorNode& operator=(const CoordinatorNode&) = delete;

  int run() {
    bound_.emplace(options_.node.max_seconds);
    // Nothing may step the build before start() makes it.
    start_wall_ = Clock::now();
    fmt::print(stderr, "termes coordinator: {} operations on a {}x{} workspace, domain {}\n",
               plan_operations_, target_.rows(), target_.cols(), options_.node.domain);
    // Here, for any coordinator that starts later (and to learn of one
    // that runs already: pump() refuses to go on if it outranks this one).
    if (!presence_.write(dds::to_wire(me_)))
      throw Stop{kExitInternal, "Fast DDS refused the coordinator's presence"};
    open_dashboard();
    start();
    give_up_ = build_->now() + max_ticks();
    while (true) {
      pump();
      if (awaiting_) {
        if (!tick_settled()) {
          resend_overdue();
          continue;
        }
        finish_tick();
      }
      if (!lost_.empty() || needs_resume_) resume_after_loss();
      admit_joiners();
      if (build_->finished()) {
        if (world_done()) return summary();
        if (world_settled() && world_->heights != target_) {
          const auto wrong = (world_->heights.array() != target_.array()).count();
          throw Stop{kExitInternal,
                     fmt::format("internal error: the build is finished, but {} cells of the "
                                 "world differ from the target",
                                 wrong)};
        }
        continue;
      }
      if (build_->robots_active() == 0) continue;  // wait for robots
      if (paused_) continue;                       // the dashboard paused the build
      if (build_->now() > give_up_)
        throw Stop{
            kExitInternal,
            fmt::format("internal error: the build did not finish within {} ticks", max_ticks())};
      step_and_publish();
    }
  }

 private:
  int64_t max_ticks() const {
    return options_.max_ticks > 0 ? options_.max_ticks
                                  : 4 * build_->graph().total_plan_ticks + 1000;
  }

  // ---- input ----

  /// Waits a little for news, then takes everything: world, robots, results.
  void pump(std::chrono::milliseconds wait = 20ms) {
    if (dds::stop_requested()) throw Stop{kExitUnfinished, "stopped before the build was done"};
    if (bound_->expired())
      throw Stop{kExitUnfinished,
                 fmt::format("out of time (--max-seconds {}) before the build was done",
                             options_.node.max_seconds)};
    wakeup_.wait_for(wait);
    take_presences();
    for (const auto& m : worlds_.take()) {
      auto d = dds::from_wire(m);
      if (!d) {
        refused(d.error());
        continue;
      }
      if (d->world != 0) continue;
      world_ = std::move(*d);
    }
    if (world_ && world_->rejected > rejected_at_start_ && started_)
      throw Stop{kExitInternal,
                 fmt::format("internal error: the world rejected a tick ({} rejected; see the "
                             "world's log): a coordinator bug",
                             world_->rejected)};
    const Grid grid = grid_of(target_);
    for (const auto& c : roster_.update(states_, state_events_, grid)) {
      if (c.appeared) {
        const auto* e = roster_.find(c.robot);
        fmt::print(stderr, "termes coordinator: robot {} is here ({})\n", c.robot,
                   e->status.on_grid() ? "on the grid" : "in the reservoir");
        joiners_.insert(c.robot);
        continue;
      }
      joiners_.erase(c.robot);
      if (!members_.count(c.robot)) continue;
      const double at = dds::wall_seconds();
      fmt::print(stderr,
                 "termes coordinator: robot {} lost ({}) at wall {:.3f}, last heard {:.3f} s "
                 "before; its work goes to the others\n",
                 c.robot, c.why, at, c.silent_seconds);
      lost_.insert(c.robot);
      detections_.push_back(c.silent_seconds);
      note_loss(c.robot, c.why);
    }
    for (const auto& m : results_.take()) {
      const auto r = dds::from_wire(m, grid);
      if (!r) {
        refused(r.error());
        continue;
      }
      const auto it = outstanding_.find(r->robot);
      // The same answer again (the agent repeats itself until the world
      // settles, and answers an assignment published twice twice).
      if (it != outstanding_.end() && it->second.assignment.sequence == r->sequence &&
          it->second.status == r->status)
        continue;
      const auto issued = seq_.find(r->robot);
      const bool earlier =
          issued != seq_.end() && r->sequence <= issued->second &&
          (it == outstanding_.end() || r->sequence < it->second.assignment.sequence);
      if (earlier) {
        // The answer to an assignment already settled, repeated: an agent
        // repeats a result until the world settles it, and the repeat can
        // arrive after the coordinator has moved on. Normal; counted only.
        ++late_results_;
        continue;
      }
      if (it == outstanding_.end() || it->second.assignment.sequence != r->sequence ||
          it->second.status) {
        // A changed answer to the outstanding assignment, or the answer to
        // one never sent: logged, and nothing changes.
        refused(
            fmt::format("ActionResult_: robot {} answers sequence {}, which is not the "
                        "assignment it has outstanding",
                        r->robot, r->sequence));
        continue;
      }
      it->second.status = r->status;
      rtt_ms_.push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - it->second.sent).count());
    }
    push_dashboard(dashboard_dirty_.exchange(false));
  }

  // ---- one coordinator per domain ----

  static uint64_t draw_instance() {
    std::random_device device;
    std::mt19937_64 bits((uint64_t{device()} << 32) ^ device() ^
                         static_cast<uint64_t>(dds::wall_ns()) ^
                         (static_cast<uint64_t>(::getpid()) << 17));
    uint64_t id = 0;
    while (id == 0) id = bits();
    return id;
  }

  /// Takes the other coordinators' presence samples, forgets those whose
  /// writer is gone, and refuses to go on (exit status 2) if one of them
  /// outranks this one (dds::outranks: one assigning already, or else the
  /// first to start). A coordinator that died is never heard: its sample
  /// went with its writer.
  void take_presences() {
    for (const auto& t : presences_.take_with_info()) {
      const dds::WriterKey key = dds::writer_key(t.info.instance_handle);
      if (!t.valid() || t.info.instance_state != dds::fdds::ALIVE_INSTANCE_STATE) {
        if (const auto it = rivals_.find(key); it != rivals_.end()) {
          fmt::print(stderr, "termes coordinator: the other coordinator (pid {} on {}) is gone\n",
                     it->second.pid, it->second.host);
          rivals_.erase(it);
        }
        continue;
      }
      const auto d = dds::from_wire(t.sample);
      if (!d) {
        refused(d.error());
        continue;
      }
      if (d->instance == me_.instance) continue;  // its own
      rivals_[key] = *d;
    }
    for (const auto& [key, rival] : rivals_) {
      const double apart = 1e-9 * static_cast<double>(me_.started_ns - rival.started_ns);
      if (dds::outranks(rival, me_)) {
        throw Stop{
            kExitBadInput,
            fmt::format(
                "another coordinator is running on domain {}{} (pid {} on {}, started {:.1f} "
                "s {} this one{}); two would hand the same robots conflicting "
                "assignments, so this one refuses to run. Stop that one first, or give "
                "this one another --domain or --partition",
                options_.node.domain,
                options_.node.partition.empty()
                    ? std::string()
                    : fmt::format(", partition \"{}\"", options_.node.partition),
                rival.pid, rival.host.empty() ? "an unnamed host" : rival.host, std::abs(apart),
                apart >= 0 ? "before" : "after", rival.assigning ? ", and assigning" : "")};
      }
      if (told_rivals_.insert(rival.instance).second)
        fmt::print(stderr,
                   "termes coordinator: another coordinator (pid {} on {}) has started on domain "
                   "{} {:.1f} s after this one; it must refuse to run\n",
                   rival.pid, rival.host, options_.node.domain, -apart);
    }
  }

  // ---- start ----

  void start() {
    // The world first: it says where the build stands.
    const auto asked = Clock::now();
    bool said = false;
    while (!world_ || world_->pending > 0) {
      pump(50ms);
      if (!said && Clock::now() - asked > 2s) {
        said = true;
        fmt::print(stderr, "termes coordinator: waiting for {} on domain {}\n",
                   world_ ? "the world to settle the tick it has pending"
                          : "a world state (is termes world running?)",
                   options_.node.domain);
      }
    }
    if (grid_of(world_->heights).rows != target_.rows() ||
        grid_of(world_->heights).cols != target_.cols())
      throw Stop{kExitBadInput,
                 fmt::format("the world is {}x{}, but the plan's workspace is {}x{}: another build",
                             world_->heights.rows(), world_->heights.cols(), target_.rows(),
                             target_.cols())};
    rejected_at_start_ = world_->rejected;
    world_ops_at_start_ = world_->version;
    bool on_grid = false;
    for (const auto& r : world_->robots) on_grid |= r.cell != kOffGrid;
    const bool restarted = world_->tick > 0 || world_->heights != plan_start_ || on_grid;
    const Plan to_run = restarted ? rest_of_plan() : plan_;
    build_ = std::make_unique<coordinator::Build>(to_run, build_options());
    if (restarted) {
      // Every robot the world has on the grid must speak up (or be dropped
      // by the world) before the build can plan around it.
      const auto deadline = Clock::now() + options_.silence + 2s;
      const auto settle = Clock::now() + 1s;
      while (Clock::now() < settle || (Clock::now() < deadline && !on_grid_robots_heard())) pump();
      std::vector<std::pair<int32_t, int32_t>> team;
      for (const auto& r : world_->robots)
        if (r.cell != kOffGrid) team.emplace_back(r.robot, r.cell);
      for (int32_t id : roster_.alive_ids()) {
        const auto& s = roster_.find(id)->status;
        if (!s.on_grid() &&
            std::none_of(team.begin(), team.end(), [&](const auto& m) { return m.first == id; }))
          team.emplace_back(id, kOffGrid);
      }
      std::sort(team.begin(), team.end());
      for (const auto& [id, cell] : team) enlist(id, cell);
      if (choose_order(static_cast<int32_t>(team.size())))
        build_ = std::make_unique<coordinator::Build>(to_run, build_options());
      build_->resume(world_->heights, team);
      fmt::print(stderr,
                 "termes coordinator: resuming at world tick {} (version {}) with {} robots, {} on "
                 "the grid\n",
                 world_->tick, world_->version, team.size(),
                 std::count_if(team.begin(), team.end(),
                               [](const auto& m) { return m.second != kOffGrid; }));
    } else {
      // The first robot starts the build; a moment more lets the others
      // that started with it join at tick 0 rather than one by one.
      while (roster_.alive_ids().empty()) pump(50ms);
      for (const auto gather = Clock::now() + kGather; Clock::now() < gather;) pump();
      if (choose_order(static_cast<int32_t>(roster_.alive_ids().size())))
        build_ = std::make_unique<coordinator::Build>(to_run, build_options());
      for (int32_t id : roster_.alive_ids()) {
        if (roster_.find(id)->status.on_grid()) continue;
        enlist(id, kOffGrid);
        build_->add_robot(id);
      }
    }
    joiners_.clear();
    offset_ = world_->tick - build_->now();
    // Nothing of the build is published before any other coordinator on
    // the domain has had the time to be heard.
    while (Clock::now() < created_ + dds::kCoordinatorDiscovery) pump();
    started_ = true;
    index_plan();
    publish_progress();
    push_dashboard(true);
  }

  coordinator::BuildOptions build_options() const {
    coordinator::BuildOptions o{.tasks = options_.tasks};
    o.coordinator.layered = layered_;
    o.coordinator.candidates = candidates_;
    return o;
  }

  /// --order faster: simulates the whole plan with the team there is (or
  /// the one expected, if larger) under termes sim's portfolio of task
  /// orders and candidate counts, and runs the shortest. Robots that join
  /// later do not change the choice. A coordinator that resumes a build
  /// decides on the whole plan as well, so that it picks what the first one
  /// would have. True if the policy differs from the build's.
  bool choose_order(int32_t team) {
    const auto before = std::pair(layered_, candidates_);
    if (options_.order != sim::TaskOrder::Faster) {
      layered_ = options_.order == sim::TaskOrder::Layers;
      return std::pair(layered_, candidates_) != before;
    }
    const int32_t k = std::max({team, options_.expect_robots, 1});
    const sim::SimResult r = sim::simulate(plan_, {.robots = k, .tasks = options_.tasks});
    layered_ = r.order == sim::TaskOrder::Layers;
    candidates_ = r.candidates;
    fmt::print(stderr,
               "termes coordinator: task order {} with {} candidate tasks (the shortest "
               "simulated with {} robots: {} ticks)\n",
               layered_ ? "layers" : "urgency", candidates_, k, r.schedule.makespan);
    return std::pair(layered_, candidates_) != before;
  }

  /// For a restarted coordinator: the plan's actions that have not
  /// happened, from the world's heights. Changes to one cell happen in plan
  /// order (the task graph orders every two writes of a cell), so the done
  /// actions are, per cell, the first world_->changes[cell] of the plan's
  /// actions on it. If the counts do not fit the plan, or the rest is not
  /// legal from the heights as they stand, the whole plan goes to
  /// Build::resume, which then plans the rest afresh.
  Plan rest_of_plan() const {
    const auto& changes = world_->changes;
    const auto cells = static_cast<size_t>(grid_of(target_).cells());
    if (changes.size() != cells) return plan_;
    Plan rest = plan_;
    rest.actions.clear();
    rest.initial = world_->heights;
    std::vector<uint32_t> done(cells, 0);
    for (const Action& a : plan_.actions) {
      auto& d = done[static_cast<size_t>(a.cell)];
      if (d < changes[static_cast<size_t>(a.cell)])
        ++d;
      else
        rest.actions.push_back(a);
    }
    if (done != changes) {
      fmt::print(stderr,
                 "termes coordinator: the world's changes do not fit the plan; "
                 "replanning the rest\n");
      return plan_;
    }
    if (const auto verdict = sim::check_plan(rest); !verdict.ok()) {
      fmt::print(stderr,
                 "termes coordinator: the plan's remaining {} actions are not legal from the "
                 "world as it stands ({}); replanning the rest\n",
                 rest.actions.size(), verdict.message());
      return plan_;
    }
    fmt::print(stderr, "termes coordinator: {} of the plan's {} actions are done; {} to go\n",
               plan_.actions.size() - rest.actions.size(), plan_.actions.size(),
               rest.actions.size());
    return rest;
  }

  bool on_grid_robots_heard() const {
    for (const auto& r : world_->robots)
      if (r.cell != kOffGrid && !roster_.alive(r.robot)) return false;
    return true;
  }

  /// Makes `id` a member of the build at `cell`, continuing its sequence
  /// numbers from what it and the world report.
  void enlist(int32_t id, int32_t cell) {
    members_.insert(id);
    cell_[id] = cell;
    uint64_t seq = seq_[id];
    if (const auto* e = roster_.find(id)) seq = std::max(seq, e->status.sequence);
    for (const auto& r : world_->robots)
      if (r.robot == id) seq = std::max(seq, r.sequence);
    seq_[id] = seq;
    robots_used_.insert(id);
  }

  /// Robots that appeared since the last tick join, if they stand in the
  /// reservoir (one found on the grid mid-build is not trusted: the world
  /// does not have it there).
  void admit_joiners() {
    for (auto it = joiners_.begin(); it != joiners_.end();) {
      const int32_t id = *it;
      const auto* e = roster_.find(id);
      if (!e || !e->alive || members_.count(id)) {
        it = joiners_.erase(it);
        continue;
      }
      if (e->status.on_grid()) {
        if (warned_on_grid_.insert(id).second)
          fmt::print(stderr,
                     "termes coordinator: robot {} reports a cell on the grid; it joins "
                     "once it is back in the reservoir\n",
                     id);
        ++it;
        continue;
      }
      enlist(id, kOffGrid);
      build_->add_robot(id);
      fmt::print(stderr, "termes coordinator: robot {} joins at tick {}\n", id,
                 build_->now() + offset_);
      it = joiners_.erase(it);
    }
  }

  // ---- ticks ----

  void step_and_publish() {
    const HeightMap before = build_->heights();
    std::vector<ScheduleEvent> events;
    while (events.empty() && !build_->finished() && build_->now() <= give_up_)
      events = build_->step();
    if (events.empty()) return;
    const Grid g = grid_of(before);
    const int64_t build_tick = events.front().tick;
    const int64_t tick = build_tick + offset_;
    const auto n = static_cast<int32_t>(events.size());
    if (!me_.assigning) {
      // From now on this coordinator keeps the domain against any that
      // comes later, whatever its clock says.
      me_.assigning = true;
      if (!presence_.write(dds::to_wire(me_)))
        throw Stop{kExitInternal, "Fast DDS refused the coordinator's presence"};
    }
    double seconds = 0;
    const bool die = die_mid_tick_ && tick >= *die_mid_tick_ && n >= 2;
    int32_t written = 0;
    for (const ScheduleEvent& e : publication_order(events)) {
      if (die && ++written == n) {
        fmt::print(stderr,
                   "termes coordinator: {}={}: dying after {} of the {} assignments of tick {}\n",
                   kDieMidTickVariable, *die_mid_tick_, n - 1, n, tick);
        std::fflush(stderr);
        std::raise(SIGKILL);
      }
      const uint64_t seq = ++seq_[e.robot];
      ScheduleEvent global = e;
      global.tick = tick;
      issued_.push_back(global);
      const dds::Assignment a = dds::Assignment::of(global, seq, n);
      const int32_t from = cell_[e.robot];
      const auto timed = robot_agent::time_action(
          options_.times, g, pose_[e.robot], e.action, e.cell, e.carry,
          from >= 0 ? before.data()[from] : 0, e.cell >= 0 ? before.data()[e.cell] : 0);
      pose_[e.robot] = timed.after;
      seconds = std::max(seconds, timed.seconds);
      const auto sent = Clock::now();
      outstanding_[e.robot] = Outstanding{.assignment = a,
                                          .event = e,
                                          .sent = sent,
                                          .sample = dds::to_wire(a, g),
                                          .last_sent = sent,
                                          .expected = std::chrono::duration<double>(timed.seconds)};
      note_issued(e);
      if (!assignments_.write(outstanding_[e.robot].sample))
        throw Stop{kExitInternal,
                   fmt::format("Fast DDS refused assignment {} of robot {}", seq, e.robot)};
    }
    makespan_seconds_ += seconds;
    awaiting_ = tick;
    if (first_tick_ < 0) first_tick_ = tick;
    last_tick_ = tick;
  }

  /// The events in an order in which every prefix is a legal tick on its
  /// own: a robot leaving a cell is published before the one that follows
  /// it in. A coordinator killed halfway through publishing then leaves the
  /// world a tick it can settle.
  std::vector<ScheduleEvent> publication_order(const std::vector<ScheduleEvent>& events) const {
    std::map<int32_t, size_t> leaving;  // cell -> event of the robot standing there
    for (size_t i = 0; i < events.size(); ++i) {
      const auto it = cell_.find(events[i].robot);
      if (it != cell_.end() && it->second != kOffGrid) leaving[it->second] = i;
    }
    std::vector<ScheduleEvent> out;
    std::vector<uint8_t> state(events.size(), 0);  // 0 new, 1 in progress, 2 done
    const auto visit = [&](auto&& self, size_t i) -> void {
      if (state[i]) return;
      state[i] = 1;
      const ScheduleEvent& e = events[i];
      if (e.action == RobotAction::Enter || e.action == RobotAction::Move)
        if (const auto it = leaving.find(e.cell); it != leaving.end() && it->second != i)
          self(self, it->second);
      state[i] = 2;
      out.push_back(e);
    };
    for (size_t i = 0; i < events.size(); ++i) visit(visit, i);
    return out;
  }

  /// What robot `robot`'s latest state says of its outstanding assignment
  /// `o`: only the assignment itself, or a later sequence number executed,
  /// acknowledges it. One naming an earlier assignment (a state written
  /// before the robot took this one) or a later one (never sent) is logged
  /// and not taken.
  void look_for_acknowledgement(int32_t robot, Outstanding& o) {
    const auto* e = roster_.find(robot);
    const auto verdict =
        e ? dds::acknowledgement(e->status, o.assignment.sequence) : dds::Acknowledgement::None;
    o.acknowledged = verdict == dds::Acknowledgement::Received;
    if (verdict != dds::Acknowledgement::Stale && verdict != dds::Acknowledgement::Unknown) return;
    if (o.ack_refused) return;
    o.ack_refused = true;
    if (stale_acks_++ < 20)
      fmt::print(stderr,
                 "termes coordinator: robot {}'s state says it is executing assignment {}, {} "
                 "assignment {} it has outstanding; not taken as an acknowledgement\n",
                 robot, e->status.executing,
                 verdict == dds::Acknowledgement::Stale ? "an earlier one than" : "not the",
                 o.assignment.sequence);
  }

  void resend_overdue() {
    const auto now = Clock::now();
    for (auto& [robot, o] : outstanding_) {
      if (o.status || lost_.count(robot)) continue;
      look_for_acknowledgement(robot, o);
      const auto wait = o.acknowledged ? std::max<std::chrono::duration<double>>(
                                             kResendAcknowledgedAfter, 2 * o.expected)
                                       : kResendAfter;
      if (now - o.last_sent < wait) continue;
      if (o.sends == 1)
        fmt::print(stderr,
                   "termes coordinator: robot {} has not answered assignment {} (tick {}) after "
                   "{:.1f} s{}; publishing it again\n",
                   robot, o.assignment.sequence, o.assignment.tick,
                   std::chrono::duration<double>(now - o.sent).count(),
                   o.acknowledged ? ", though it acknowledged it" : ", nor acknowledged it");
      if (!assignments_.write(o.sample))
        throw Stop{kExitInternal, fmt::format("Fast DDS refused assignment {} of robot {}",
                                              o.assignment.sequence, robot)};
      o.last_sent = now;
      ++o.sends;
      ++resent_;
    }
  }

  bool tick_settled() const {
    if (!world_ || world_->tick <= *awaiting_) return false;
    for (const auto& [robot, o] : outstanding_)
      if (!o.status && !lost_.count(robot)) return false;
    return true;
  }

  void finish_tick() {
    for (const auto& [robot, o] : outstanding_) {
      if (o.status == dds::ActionStatus::Done) {
        const ScheduleEvent& e = o.event;
        if (e.action == RobotAction::Enter || e.action == RobotAction::Move) cell_[robot] = e.cell;
        if (e.action == RobotAction::Exit) cell_[robot] = kOffGrid;
        if (is_block_action(e.action)) {
          ++operations_;
          credit(robot);
        }
      } else if (o.status == dds::ActionStatus::Failed) {
        fmt::print(stderr,
                   "termes coordinator: robot {} failed assignment {} (tick {}); replanning\n",
                   robot, o.assignment.sequence, o.assignment.tick);
        needs_resume_ = true;
      }
    }
    outstanding_.clear();
    awaiting_.reset();
    publish_progress();
  }

  /// After a loss or a failure: wait until the world has the lost robots
  /// off the grid, then resume from its heights with the robots left.
  void resume_after_loss() {
    const auto deadline = Clock::now() + options_.silence + 2s;
    const auto world_has = [&](int32_t id) {
      for (const auto& r : world_->robots)
        if (r.robot == id && r.cell != kOffGrid) return true;
      return false;
    };
    while (Clock::now() < deadline && std::any_of(lost_.begin(), lost_.end(), world_has)) pump();
    std::vector<std::pair<int32_t, int32_t>> team;
    for (int32_t id : members_) {
      if (lost_.count(id)) continue;
      int32_t cell = cell_[id];
      for (const auto& r : world_->robots)
        if (r.robot == id && r.cell != cell) {
          fmt::print(stderr,
                     "termes coordinator: robot {} is on cell {} by the world's account, {} by "
                     "mine; the world wins\n",
                     id, r.cell, cell);
          cell = cell_[id] = r.cell;
        }
      team.emplace_back(id, cell);
    }
    for (int32_t id : lost_) {
      members_.erase(id);
      cell_.erase(id);
      pose_.erase(id);
    }
    reassigned_ += static_cast<int64_t>(lost_.size());
    const std::set<int32_t> gone = lost_;
    lost_.clear();
    needs_resume_ = false;
    build_->resume(world_->heights, team);
    ops_at_resume_ = operations_;
    note_resumption(gone, team);
    index_plan();
    offset_ = world_->tick - build_->now();
    give_up_ = build_->now() + max_ticks();
    fmt::print(stderr, "termes coordinator: resumed at tick {} with {} robots ({} resumptions)\n",
               world_->tick, team.size(), build_->resumptions());
    publish_progress();
    push_dashboard(true);
  }

  /// The world has settled every tick published.
  bool world_settled() const {
    return world_ && world_->pending == 0 && (last_tick_ < 0 || world_->tick > last_tick_);
  }
  bool world_done() const { return world_settled() && world_->heights == target_; }

  void publish_progress() {
    dds::BuildProgress p;
    p.coordinator = options_.coordinator_id;
    p.operations_done = operations_;
    p.operations_total = operations_total();
    p.tick = std::max<int64_t>(0, build_->now() + offset_);
    p.robots_active = build_->robots_active();
    p.reassignments = reassigned_ + build_->stats().reassignments;
    p.finished = build_->finished();
    progress_.write(dds::to_wire(p));
  }

  /// What is done plus what the plan being executed still holds.
  int64_t operations_total() const {
    if (!build_) return plan_operations_;
    const int64_t total = build_->resumptions()
                              ? ops_at_resume_ + build_->current_plan().operations()
                              : plan_operations_;
    return std::max(total, operations_);
  }

  // ---- the live dashboard (termes::dashboard; no DDS in it) ----

  void open_dashboard() {
    if (!options_.http) return;
    dashboard::DashboardOptions o;
    o.address = *options_.http;
    o.token = dashboard::token_from(options_.http_token);
    o.title = std::filesystem::path(options_.input).filename().string();
    try {
      dashboard_ = std::make_unique<dashboard::DashboardServer>(o);
    } catch (const std::system_error& e) {
      throw Stop{kExitBadInput, fmt::format("--http: {}", e.what())};
    }
    const auto control = [this](bool pause) {
      return [this, pause](const nlohmann::json&) {
        const bool changed = paused_.exchange(pause) != pause;
        if (changed) {
          const std::string text =
              pause ? "paused from the dashboard: no new ticks are issued; robots wait"
                    : "resumed from the dashboard";
          dashboard_->record({{"kind", "control"}, {"tick", shown_tick_.load()}, {"text", text}});
          fmt::print(stderr, "termes coordinator: {}\n", text);
          dashboard_dirty_ = true;
        }
        return nlohmann::json{{"paused", pause},
                              {"changed", changed},
                              {"text", changed ? (pause ? "paused" : "resumed")
                                               : (pause ? "already paused" : "not paused")}};
      };
    };
    dashboard_->add_command("pause", control(true));
    dashboard_->add_command("resume", control(false));
    fmt::print(stderr, "termes coordinator: dashboard at {} ({})\n", dashboard_->url(),
               o.token.empty() ? "read-only: no --http-token or TERMES_HTTP_TOKEN"
                               : "pause and resume with the token");
    push_dashboard(true);
  }

  /// Per cell, the trips of the plan being executed, in plan order, and the
  /// task of each: the k-th block action issued on a cell is the cell's
  /// k-th trip, since the task graph orders every two writes of a cell.
  void index_plan() {
    const auto& g = build_->graph();
    const auto cells = static_cast<size_t>(grid_of(target_).cells());
    cell_trips_.assign(cells, {});
    cell_ops_issued_.assign(cells, 0);
    trip_task_.assign(g.trips.size(), -1);
    for (size_t t = 0; t < g.tasks.size(); ++t)
      for (int32_t k = 0; k < g.tasks[t].trip_count; ++k)
        trip_task_[static_cast<size_t>(g.tasks[t].first_trip + k)] = static_cast<int32_t>(t);
    for (size_t j = 0; j < g.trips.size(); ++j)
      cell_trips_[static_cast<size_t>(g.trips[j].cell)].push_back(static_cast<int64_t>(j));
  }

  std::string cell_name(int32_t cell) const {
    if (cell < 0) return "the reservoir";
    const auto cols = static_cast<int32_t>(target_.cols());
    return fmt::format("({}, {})", cell / cols, cell % cols);
  }

  /// What the dashboard says of an event just issued to its robot.
  void note_issued(const ScheduleEvent& e) {
    if (!dashboard_) return;
    Board& b = board_[e.robot];
    b.pending_task = -1;
    switch (e.action) {
      case RobotAction::Enter:
        b.doing = fmt::format("enter at {}{}", cell_name(e.cell), e.carry ? " with a block" : "");
        break;
      case RobotAction::Move: b.doing = "move to " + cell_name(e.cell); break;
      case RobotAction::Exit: b.doing = "exit"; break;
      case RobotAction::Place:
      case RobotAction::Remove: {
        const auto cell = static_cast<size_t>(e.cell);
        if (cell < cell_trips_.size()) {
          auto& n = cell_ops_issued_[cell];
          if (n < cell_trips_[cell].size())
            b.pending_task = trip_task_[static_cast<size_t>(cell_trips_[cell][n])];
          ++n;
        }
        b.doing = fmt::format("{} on {}", e.action == RobotAction::Place ? "place" : "remove",
                              cell_name(e.cell));
        break;
      }
      default: b.doing.clear();
    }
  }

  /// A block action of `robot` is done: it counts for the robot and its task.
  void credit(int32_t robot) {
    if (!dashboard_) return;
    Board& b = board_[robot];
    ++b.operations;
    if (b.pending_task >= 0) {
      b.task = b.pending_task;
      b.tasks.insert({build_->resumptions(), b.task});
    }
  }

  void note_loss(int32_t robot, const std::string& why) {
    if (!dashboard_) return;
    Board& b = board_[robot];
    b.lost = true;
    const auto at = cell_.find(robot);
    const int32_t cell = at == cell_.end() ? kOffGrid : at->second;
    const std::string text =
        cell != kOffGrid ? fmt::format("robot {} lost ({}) on {}, mid-trip; last doing: {}", robot,
                                       why, cell_name(cell), b.doing.empty() ? "nothing" : b.doing)
                         : fmt::format("robot {} lost ({}) in the reservoir", robot, why);
    dashboard_->record({{"kind", "lost"},
                        {"tick", world_ ? world_->tick : 0},
                        {"robot", robot},
                        {"why", why},
                        {"text", text}});
    b.doing.clear();
    push_dashboard(true);
  }

  /// The build resumed without `gone`: their unfinished work went back to
  /// the ready set, and the robots left take it from there. The first of
  /// them to act on a cell the lost robot was heading for is not known
  /// here (the core plans trips whole), so the event names the team.
  void note_resumption(const std::set<int32_t>& gone,
                       const std::vector<std::pair<int32_t, int32_t>>& team) {
    if (!dashboard_ || gone.empty()) return;
    std::vector<int32_t> left;
    for (const auto& m : team) left.push_back(m.first);
    std::vector<int32_t> lost(gone.begin(), gone.end());
    const auto list = [](const std::vector<int32_t>& ids) {
      std::string out;
      for (const int32_t id : ids) out += (out.empty() ? "" : ", ") + std::to_string(id);
      return out.empty() ? std::string("nobody") : out;
    };
    for (const int32_t id : lost) {
      const Board& b = board_[id];
      const std::string task =
          b.task >= 0 ? fmt::format(" (its last task was {})", b.task) : std::string();
      dashboard_->record(
          {{"kind", "reassigned"},
           {"tick", world_ ? world_->tick : 0},
           {"robot", id},
           {"to", left},
           {"text", fmt::format("robot {} left{}: its unfinished work went back to the ready set "
                                "and the build resumed with robots {}; {} of {} operations to go",
                                id, task, list(left), operations_total() - operations_,
                                operations_total())}});
    }
  }

  /// Sends the dashboard the build as it stands, at most every
  /// kDashboardPeriod unless `force`.
  void push_dashboard(bool force) {
    if (!dashboard_) return;
    const auto now = Clock::now();
    if (!force && now - dashboard_pushed_ < kDashboardPeriod) return;
    dashboard_pushed_ = now;
    using nlohmann::json;
    const auto cells = static_cast<size_t>(grid_of(target_).cells());
    const HeightMap& shown = world_ ? world_->heights : plan_start_;
    json s;
    const bool finished = build_ && build_->finished() && world_done();
    s["phase"] = finished                                 ? "finished"
                 : !started_                              ? "waiting for the world and robots"
                 : paused_                                ? "paused"
                 : build_ && build_->robots_active() == 0 ? "waiting for robots"
                                                          : "building";
    s["paused"] = paused_.load();
    s["finished"] = finished;
    s["rows"] = target_.rows();
    s["cols"] = target_.cols();
    s["tick"] = world_ ? world_->tick : 0;
    shown_tick_ = world_ ? world_->tick : 0;
    s["heights"] = std::vector<int32_t>(shown.data(), shown.data() + cells);
    s["target"] = std::vector<int32_t>(target_.data(), target_.data() + cells);
    s["operations_done"] = operations_;
    s["operations_total"] = operations_total();
    s["robots_active"] = build_ ? build_->robots_active() : 0;
    s["reassignments"] = reassigned_ + (build_ ? build_->stats().reassignments : 0);
    s["resumptions"] = build_ ? build_->resumptions() : 0;
    std::set<int32_t> ids(members_.begin(), members_.end());
    for (const auto& [id, e] : roster_.entries()) ids.insert(id);
    for (const auto& [id, b] : board_) ids.insert(id);
    json robots = json::array();
    for (const int32_t id : ids) {
      const auto* e = roster_.find(id);
      const Board* b = board_.count(id) ? &board_.at(id) : nullptr;
      int32_t cell = e ? e->status.cell : kOffGrid;
      bool carrying = e && e->status.carrying;
      if (world_)
        for (const auto& r : world_->robots)
          if (r.robot == id) {
            cell = r.cell;
            carrying = r.carrying;
          }
      const bool member = members_.count(id) > 0;
      const bool alive = e && e->alive;
      std::string state = !alive   ? "lost"
                          : member ? (cell != kOffGrid ? "on the grid" : "in the reservoir")
                          : joiners_.count(id) ? "joining"
                          : b && b->lost       ? "lost"
                                               : "not in the build";
      const char* health = !e                                               ? "unknown"
                           : e->status.health == dds::RobotHealth::Ok       ? "ok"
                           : e->status.health == dds::RobotHealth::Degraded ? "degraded"
                                                                            : "failed";
      robots.push_back({{"id", id},
                        {"state", state},
                        {"cell", cell},
                        {"carrying", carrying},
                        {"health", health},
                        {"sequence", e ? e->status.sequence : 0},
                        {"operations", b ? b->operations : 0},
                        {"tasks", b ? static_cast<int64_t>(b->tasks.size()) : 0},
                        {"task", b ? b->task : -1},
                        {"doing", b && member ? b->doing : std::string()}});
    }
    s["robots"] = std::move(robots);
    dashboard_->publish(std::move(s));
  }

  // The build as one schedule, judged by the independent checker before
  // it is written. Only a build this coordinator ran from the first tick
  // with every robot kept makes one: a lost robot vanishes mid-trip.
  void write_schedule_file() const {
    if (options_.schedule.empty()) return;
    if (first_tick_ != 0 || !detections_.empty() || build_->resumptions() > 0) {
      fmt::print(stderr,
                 "termes coordinator: schedule not written: the build was resumed or lost a "
                 "robot, so its events are not one schedule\n");
      return;
    }
    Schedule s;
    s.workspace = grid_of(target_);
    if (plan_start_ != HeightMap::Zero(target_.rows(), target_.cols())) s.initial = plan_start_;
    s.target = target_;
    s.events = issued_;
    std::sort(s.events.begin(), s.events.end(), [](const ScheduleEvent& a, const ScheduleEvent& b) {
      return std::pair(a.tick, a.robot) < std::pair(b.tick, b.robot);
    });
    for (const ScheduleEvent& e : s.events) s.robots = std::max(s.robots, e.robot + 1);
    s.makespan = s.events.empty() ? 0 : s.events.back().tick + 1;
    const auto verdict = sim::check_schedule(s);
    if (!verdict.ok())
      throw Stop{kExitInternal, "the issued schedule is illegal: " + verdict.message()};
    termes::write_schedule(s, options_.schedule);
    fmt::print(stderr, "termes coordinator: wrote the checked schedule to {}\n", options_.schedule);
  }

  int summary() {
    write_schedule_file();
    publish_progress();
    if (dashboard_) {
      push_dashboard(true);
      dashboard_->flush(1000ms);  // let the open pages see the end
    }
    const double wall = std::chrono::duration<double>(Clock::now() - start_wall_).count();
    const int64_t ticks = last_tick_ < 0 ? 0 : last_tick_ + 1 - first_tick_;
    // Every thread of the process, Fast DDS's included.
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                       1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
    fmt::print(
        "coordinator: makespan_seconds={:.1f} ticks={} operations={} world_operations={} "
        "plan_operations={} robots_used={} resumptions={} reassignments={} robots_lost={} "
        "rejected=0 wall_seconds={:.2f} cpu_seconds={:.2f} cpu_ms_per_action={:.3f} "
        "rtt_p50_ms={:.3f} rtt_p99_ms={:.3f} detect_max_s={:.3f} refused_samples={} "
        "undecodable_samples={} resent_assignments={} stale_acknowledgements={} late_results={} "
        "order={} candidates={}\n",
        makespan_seconds_, ticks, operations_, world_->version - world_ops_at_start_,
        plan_operations_, robots_used_.size(), build_->resumptions(),
        reassigned_ + build_->stats().reassignments, detections_.size(), wall, cpu,
        rtt_ms_.empty() ? 0.0 : 1e3 * cpu / static_cast<double>(rtt_ms_.size()),
        percentile(rtt_ms_, 0.5), percentile(rtt_ms_, 0.99),
        detections_.empty() ? 0.0 : *std::max_element(detections_.begin(), detections_.end()),
        refused_, dds::undecodable_samples().load(), resent_, stale_acks_, late_results_,
        layered_ ? "layers" : "urgency", candidates_);
    std::fflush(stdout);
    return kExitBuilt;
  }

  void refused(const std::string& why) {
    if (refused_++ < 20) fmt::print(stderr, "termes coordinator: refused a sample: {}\n", why);
  }

  CoordinatorNodeOptions options_;
  HeightMap target_;
  HeightMap plan_start_;
  int64_t plan_operations_;
  Plan plan_;
  std::unique_ptr<coordinator::Build> build_;
  bool layered_ = false;  ///< the task order (choose_order)
  int32_t candidates_ = coordinator::CoordinatorOptions{}.candidates;
  dds::Participant participant_;
  dds::Wakeup wakeup_;
  dds::ReaderEvents world_events_;
  dds::ReaderEvents result_events_;
  dds::ReaderEvents state_events_;
  dds::ReaderEvents presence_events_;
  dds::RobotRoster roster_;
  dds::Writer<wire::Assignment_> assignments_;
  dds::Writer<wire::BuildProgress_> progress_;
  dds::Writer<wire::CoordinatorPresence_> presence_;
  dds::Reader<wire::WorldState_> worlds_;
  dds::Reader<wire::ActionResult_> results_;
  dds::Reader<wire::RobotState_> states_;
  dds::Reader<wire::CoordinatorPresence_> presences_;
  Clock::time_point created_;    ///< when the participant was made
  dds::CoordinatorPresence me_;  ///< this coordinator's presence, as published
  std::map<dds::WriterKey, dds::CoordinatorPresence> rivals_;  ///< by instance handle
  std::set<uint64_t> told_rivals_;  ///< rivals this one has said it outranks

  std::optional<dds::RunBound> bound_;
  Clock::time_point start_wall_;
  std::optional<dds::WorldSnapshot> world_;
  bool started_ = false;
  uint64_t rejected_at_start_ = 0;
  int64_t resent_ = 0;         ///< assignments published again for want of an answer
  uint64_t stale_acks_ = 0;    ///< stale or unknown acknowledgements refused
  uint64_t late_results_ = 0;  ///< repeated answers to assignments already settled
  uint64_t world_ops_at_start_ = 0;
  int64_t offset_ = 0;  ///< world tick = build tick + offset_
  int64_t give_up_ = 0;
  std::optional<int64_t> awaiting_;  ///< the world tick published and not settled yet
  std::map<int32_t, Outstanding> outstanding_;
  std::set<int32_t> members_;  ///< robots in the build
  std::set<int32_t> joiners_;  ///< robots that appeared and may join
  std::set<int32_t> lost_;     ///< members lost since the last resumption
  std::set<int32_t> warned_on_grid_;
  std::set<int32_t> robots_used_;
  bool needs_resume_ = false;
  std::map<int32_t, int32_t> cell_;  ///< per member: its cell as results report it
  std::map<int32_t, uint64_t> seq_;  ///< per robot: last sequence number used
  std::map<int32_t, robot_agent::Pose> pose_;
  int64_t operations_ = 0;
  int64_t ops_at_resume_ = 0;
  int64_t reassigned_ = 0;
  int64_t first_tick_ = -1, last_tick_ = -1;
  std::vector<ScheduleEvent> issued_;  ///< every event assigned, with world ticks
  double makespan_seconds_ = 0;
  std::vector<double> rtt_ms_;
  std::vector<double> detections_;
  uint64_t refused_ = 0;
  const std::optional<int64_t> die_mid_tick_ = die_mid_tick_from_environment();  ///< test hook

  /// What the dashboard shows of one robot beyond its state sample.
  struct Board {
    int64_t operations = 0;                       ///< block actions done
    std::set<std::pair<int64_t, int32_t>> tasks;  ///< (resumption, task) it acted in
    int32_t task = -1;                            ///< of its last block action done
    int32_t pending_task = -1;                    ///< of the block action in flight
    std::string doing;                            ///< its last assignment, in words
    bool lost = false;
  };
  std::map<int32_t, Board> board_;
  std::vector<std::vector<int64_t>> cell_trips_;  ///< per cell: its trips, in plan order
  std::vector<size_t> cell_ops_issued_;           ///< per cell: block actions issued
  std::vector<int32_t> trip_task_;
  Clock::time_point dashboard_pushed_{};
  std::atomic<bool> paused_{false};           ///< set from the dashboard's thread
  std::atomic<bool> dashboard_dirty_{false};  ///< a command changed something to show
  std::atomic<int64_t> shown_tick_{0};
  /// Last, so that it stops (and its commands with it) before the rest goes.
  std::unique_ptr<dashboard::DashboardServer> dashboard_;
};

}  // namespace

int run_coordinator(const CoordinatorNodeOptions& options) {
  dds::install_stop_handlers();
  dds::route_fastdds_log_to_stderr();
  try {
    Plan plan = load_plan(options);
    CoordinatorNode node(options, std::move(plan));
    return node.run();
  } catch (const Stop& s) {
    fmt::print(stderr, "termes coordinator: {}\n", s.message);
    return s.status;
  } catch (const InputError& e) {
    fmt::print(stderr, "termes coordinator: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const dds::DdsError& e) {
    fmt::print(stderr, "termes coordinator: {}\n", e.what());
    return kExitInternal;
  } catch (const std::logic_error& e) {  // a bug of ours, such as an illegal plan
    fmt::print(stderr, "termes coordinator: internal error: {}\n", e.what());
    return kExitInternal;
  }
}

}  // namespace termes::coordinator_node

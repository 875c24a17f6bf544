#include "termes/coordinator/Build.hpp"

#include <algorithm>
#include <stdexcept>

#include "termes/planner/Reconfiguration.hpp"
#include "termes/sim/PlanChecker.hpp"

namespace termes::coordinator {

Build::Build(Plan plan, BuildOptions options)
    : plan_(std::move(plan)), options_(std::move(options)) {
  current_ = std::make_unique<Plan>(plan_);
  start_core({});
}

void Build::start_core(std::vector<std::pair<int32_t, int32_t>> robots) {
  graph_ =
      std::make_unique<planner::TaskGraph>(planner::build_task_graph(*current_, options_.tasks));
  core_ = std::make_unique<Coordinator>(*current_, *graph_, options_.coordinator);
  ids_.clear();
  index_.clear();
  for (const auto& [id, cell] : robots) add_robot(id, cell);
}

void Build::add_robot(int32_t id, int32_t cell) {
  if (index_.count(id)) throw std::invalid_argument("add_robot: robot id already in the build");
  index_[id] = core_->add_robot(cell);
  ids_.push_back(id);
  if (leaving_.count(id)) core_->remove_robot(index_[id]);
}

void Build::remove_robot(int32_t id) {
  const auto it = index_.find(id);
  if (it == index_.end()) throw std::invalid_argument("remove_robot: no such robot");
  leaving_.insert(id);
  core_->remove_robot(it->second);
}

Plan Build::rest_of_work(const HeightMap& heights) const {
  // First choice: the current plan's actions that have not happened, in
  // plan order, from the heights as they are. Nothing done is redone. The
  // pipelined schedule may have done a later action before an earlier one
  // that never happened, so the checker decides whether that is legal.
  Plan rest = *current_;
  rest.actions.clear();
  rest.initial = heights;
  const int64_t local_now = core_->now();
  for (const planner::Trip& trip : graph_->trips) {
    const int64_t t = core_->action_tick(static_cast<int64_t>(&trip - graph_->trips.data()));
    if (t < 0 || t >= local_now) rest.actions.push_back(current_->actions[trip.action]);
  }
  if (sim::check_plan(rest).ok()) return rest;
  // Otherwise plan afresh from what stands. On a trimmed workspace that may
  // take a tree other than the options' (plan_resumption), so check it.
  Plan fresh = planner::plan_resumption(plan_, heights, options_.replanning);
  const auto verdict = sim::check_plan(fresh);
  if (!verdict.ok())
    throw std::logic_error("build: the resumed plan is illegal: " + verdict.message());
  return fresh;
}

void Build::resume(const HeightMap& heights,
                   const std::vector<std::pair<int32_t, int32_t>>& robots) {
  past_ += core_->stats();
  offset_ = now();
  ++resumptions_;
  current_ = std::make_unique<Plan>(rest_of_work(heights));
  start_core(robots);
}

std::vector<ScheduleEvent> Build::step() {
  const int64_t tick = now();
  std::vector<ScheduleEvent> events = core_->step();
  for (ScheduleEvent& e : events) {
    e.tick = tick;
    e.robot = ids_[e.robot];
  }
  std::sort(events.begin(), events.end(),
            [](const ScheduleEvent& a, const ScheduleEvent& b) { return a.robot < b.robot; });
  return events;
}

CoordinatorStats Build::stats() const {
  CoordinatorStats s = core_->stats();
  s += past_;
  return s;
}

}  // namespace termes::coordinator

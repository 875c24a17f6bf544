#include "termes/dds/RobotRoster.hpp"

#include <fmt/format.h>

#include "termes/dds/Convert.hpp"

namespace termes::dds {

RobotRoster::RobotRoster(std::string node, std::chrono::milliseconds silence,
                         std::chrono::milliseconds confirm)
    : node_(std::move(node)), silence_(silence), confirm_(confirm) {}

void RobotRoster::suspect(int32_t robot, const char* why) {
  auto it = robots_.find(robot);
  if (it != robots_.end() && it->second.alive && !it->second.suspected) it->second.suspected = why;
}

void RobotRoster::lose(int32_t robot, const char* why, std::vector<Change>& out) {
  auto it = robots_.find(robot);
  if (it == robots_.end() || !it->second.alive) return;
  it->second.alive = false;
  it->second.suspected = nullptr;
  const double silent =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.last_heard)
          .count();
  out.push_back({robot, false, why, silent});
}

std::vector<RobotRoster::Change> RobotRoster::update(Reader<wire::RobotState_>& reader,
                                                     ReaderEvents& events, const Grid& grid) {
  std::vector<Change> out;
  const auto now = std::chrono::steady_clock::now();
  for (const auto& t : reader.take_with_info()) {
    const WriterKey instance = writer_key(t.info.instance_handle);
    if (!t.valid()) {
      const auto it = instances_.find(instance);
      if (it == instances_.end()) continue;
      if (t.info.instance_state == fdds::NOT_ALIVE_DISPOSED_INSTANCE_STATE)
        suspect(it->second, "disposed");
      else if (t.info.instance_state == fdds::NOT_ALIVE_NO_WRITERS_INSTANCE_STATE)
        suspect(it->second, "no writers");
      continue;
    }
    const auto d = from_wire(t.sample, grid);
    if (!d) {
      // Rate-limited: a broken peer may send thousands.
      if (refused_++ < 20)
        fmt::print(stderr, "termes {}: refused a sample: {}\n", node_, d.error());
      continue;
    }
    instances_[instance] = d->robot;
    Entry& e = robots_[d->robot];
    e.status = *d;
    e.writer = writer_key(t.info.publication_handle);
    e.last_heard = now;
    e.last_heard_wall_ns = wall_ns();
    e.suspected = nullptr;  // it speaks, so it lives
    if (!e.alive) {
      e.alive = true;
      out.push_back({d->robot, true, "", 0});
    }
  }
  for (const auto& l : events.take_liveliness()) {
    if (l.alive) continue;  // a robot comes back with its next sample
    for (auto& [robot, e] : robots_)
      if (e.alive && e.writer == l.writer) suspect(robot, "liveliness");
  }
  for (auto& [robot, e] : robots_) {
    if (!e.alive) continue;
    if (e.suspected && now - e.last_heard > confirm_)
      lose(robot, e.suspected, out);
    else if (now - e.last_heard > silence_)
      lose(robot, "silent", out);
  }
  return out;
}

const RobotRoster::Entry* RobotRoster::find(int32_t robot) const {
  const auto it = robots_.find(robot);
  return it == robots_.end() ? nullptr : &it->second;
}

bool RobotRoster::alive(int32_t robot) const {
  const Entry* e = find(robot);
  return e && e->alive;
}

std::vector<int32_t> RobotRoster::alive_ids() const {
  std::vector<int32_t> out;
  for (const auto& [robot, e] : robots_)
    if (e.alive) out.push_back(robot);
  return out;
}

}  // namespace termes::dds

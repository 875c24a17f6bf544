#pragma once
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "termes/dds/Endpoints.hpp"
#include "termes/dds/Messages.hpp"
#include "termes/dds/Node.hpp"

namespace termes::dds {

/// Who is alive among the robots that publish on rt/termes/robot_state, as
/// the world and the coordinator both need to know it. A robot appears with
/// its first valid state sample. Its writer losing liveliness (a process
/// that died: about kRobotLivelinessLease), or its instance being disposed
/// or left without writers, makes it suspect; a suspect is lost once it has
/// been silent for `confirm`, and any robot once silent for `silence` (a
/// stream that stalls while the writer lives on). The confirmation is
/// there because Fast DDS 2.9 also reports such changes, now and then, for
/// live writers of other processes when some unrelated participant dies: a
/// robot that spoke within `confirm` is not lost. A lost robot that speaks
/// again appears again.
class RobotRoster {
 public:
  /// What the roster knows of one robot.
  struct Entry {
    RobotStatus status;  ///< its last valid state sample
    WriterKey writer{};
    std::chrono::steady_clock::time_point last_heard;
    int64_t last_heard_wall_ns = 0;
    bool alive = false;
    const char* suspected = nullptr;  ///< why it may be gone, until it speaks again
  };
  /// A robot that appeared or was lost in one update().
  struct Change {
    int32_t robot = 0;
    bool appeared = false;      ///< false: lost
    std::string why;            ///< for a loss: "liveliness", "disposed", "no writers" or "silent"
    double silent_seconds = 0;  ///< how long before the loss it was last heard
  };

  /// `node` prefixes the lines it logs to stderr (malformed samples).
  RobotRoster(std::string node, std::chrono::milliseconds silence,
              std::chrono::milliseconds confirm = kRobotStateDeadline);

  /// Takes every waiting sample of `reader` and every liveliness change
  /// `events` queued, decodes the samples against `grid` (refusing
  /// malformed ones on stderr), and returns who appeared and who was lost.
  std::vector<Change> update(Reader<wire::RobotState_>& reader, ReaderEvents& events,
                             const Grid& grid);

  const Entry* find(int32_t robot) const;
  bool alive(int32_t robot) const;
  /// Ids of the robots alive now, ascending.
  std::vector<int32_t> alive_ids() const;
  const std::map<int32_t, Entry>& entries() const { return robots_; }

 private:
  void lose(int32_t robot, const char* why, std::vector<Change>& out);
  void suspect(int32_t robot, const char* why);

  std::string node_;
  std::chrono::milliseconds silence_;
  std::chrono::milliseconds confirm_;
  std::map<int32_t, Entry> robots_;
  std::map<WriterKey, int32_t> instances_;  // instance handle -> robot, for samples without data
  uint64_t refused_ = 0;
};

}  // namespace termes::dds

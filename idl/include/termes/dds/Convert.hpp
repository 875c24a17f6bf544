#pragma once
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "termes/core/HeightMap.hpp"
#include "termes/dds/Messages.hpp"
#include "termes/msg/ActionResult.h"
#include "termes/msg/Assignment.h"
#include "termes/msg/BuildProgress.h"
#include "termes/msg/CoordinatorPresence.h"
#include "termes/msg/RobotState.h"
#include "termes/msg/WorldState.h"

/// One conversion pair per message between the generated wire types and the
/// plain structs of Messages.hpp (after rmf_traffic_ros2's convert_*.cpp).
/// to_wire trusts its input, which termes made; from_wire trusts nothing: it
/// checks every field against the limits of core/Limits.hpp and the grid,
/// and reports the first problem instead of crashing.
namespace termes::dds {

namespace wire = termes::msg::dds_;

/// A value decoded from the wire, or the reason it was refused: one line
/// naming the message type and field, e.g. "RobotState_: robot_id 70000 is
/// outside [0, 65536)".
template <class T>
class Decoded {
 public:
  Decoded(T value) : value_(std::move(value)) {}  // NOLINT: implicit, like std::expected
  static Decoded failure(std::string error) { return Decoded(std::move(error), 0); }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  /// The value; calling it on a failure is a bug (std::logic_error).
  const T& value() const {
    if (!value_) throw std::logic_error("Decoded::value() on a failure: " + error_);
    return *value_;
  }
  const T& operator*() const { return value(); }
  const T* operator->() const { return &value(); }
  /// Empty when ok().
  const std::string& error() const { return error_; }

 private:
  Decoded(std::string error, int) : error_(std::move(error)) {}
  std::optional<T> value_;
  std::string error_;
};

/// Robot state. `grid` is the workspace the robot stands in.
wire::RobotState_ to_wire(const RobotStatus& status, const Grid& grid);
Decoded<RobotStatus> from_wire(const wire::RobotState_& sample, const Grid& grid);

/// Assignments.
wire::Assignment_ to_wire(const Assignment& assignment, const Grid& grid);
Decoded<Assignment> from_wire(const wire::Assignment_& sample, const Grid& grid);

/// Action results.
wire::ActionResult_ to_wire(const ActionResult& result, const Grid& grid);
Decoded<ActionResult> from_wire(const wire::ActionResult_& sample, const Grid& grid);

/// World state: the grid is the snapshot's own, so no grid is passed; a
/// reader compares grid_of(snapshot.heights) with the workspace it expects.
wire::WorldState_ to_wire(const WorldSnapshot& snapshot);
Decoded<WorldSnapshot> from_wire(const wire::WorldState_& sample);

/// Build progress.
wire::BuildProgress_ to_wire(const BuildProgress& progress);
Decoded<BuildProgress> from_wire(const wire::BuildProgress_& sample);

/// Coordinator presence.
wire::CoordinatorPresence_ to_wire(const CoordinatorPresence& presence);
Decoded<CoordinatorPresence> from_wire(const wire::CoordinatorPresence_& sample);

}  // namespace termes::dds

#pragma once
#include <cstdint>

/// Documented hard limits on every input termes reads. Each parser rejects
/// input past these with an InputError rather than running out of memory.
namespace termes::limits {

/// Tallest tower a structure file may ask for. Ramps grow with the square of
/// the height, so taller towers make plans that no robot team could execute.
inline constexpr int32_t kMaxHeight = 1000;
/// Largest number of rows or columns in a structure file.
inline constexpr int32_t kMaxInputSide = 10000;
/// Largest workspace (input plus ramp padding), in cells.
inline constexpr int64_t kMaxWorkspaceCells = int64_t{1} << 25;
/// Largest structure file, in bytes.
inline constexpr int64_t kMaxStructureBytes = int64_t{256} << 20;
/// Largest plan file, in bytes.
inline constexpr int64_t kMaxPlanBytes = int64_t{2} << 30;
/// Most actions a plan may hold.
inline constexpr int64_t kMaxPlanActions = int64_t{100} << 20;
/// Longest explicit route an action may carry, in cells.
inline constexpr int64_t kMaxRouteLength = int64_t{1} << 20;
/// Longest tree name in a plan file; names are letters, digits and . _ + -
/// so that they need no escaping wherever they are written.
inline constexpr int64_t kMaxTreeName = 64;
/// Largest multi-robot schedule file, in bytes.
inline constexpr int64_t kMaxScheduleBytes = int64_t{2} << 30;
/// Most events a schedule may hold (each is one robot's action in one tick).
inline constexpr int64_t kMaxScheduleEvents = int64_t{100} << 20;
/// Most robots a schedule may name.
inline constexpr int32_t kMaxRobots = int32_t{1} << 16;
/// Longest makespan a schedule may claim, in ticks. Empty ticks cost the
/// checker nothing, so this only keeps tick arithmetic far from overflow.
inline constexpr int64_t kMaxMakespan = int64_t{1} << 40;
/// Largest per-robot sequence number a DDS message may carry. A node uses
/// one per action, so no honest fleet comes near it, and the coordinator's
/// next number can never wrap round to 0, which every agent refuses.
inline constexpr uint64_t kMaxSequence = uint64_t{1} << 62;

}  // namespace termes::limits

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

}  // namespace termes::limits

#pragma once
#include <string>
#include <string_view>

#include "termes/core/Schedule.hpp"

namespace termes {

/// Format tag of the multi-robot schedule file.
inline constexpr std::string_view kScheduleFormat = "termes-schedule/1";

/// Serialises a schedule as `termes-schedule/1` JSON, one event per line.
std::string format_schedule(const Schedule& schedule);
/// Writes format_schedule() to `path` ("-" is standard output), streaming
/// through a bounded buffer so that huge schedules never exist as one string.
void write_schedule(const Schedule& schedule, const std::string& path);

/// Parses `termes-schedule/1` JSON. Structural errors (types, ranges, sizes,
/// events out of (tick, robot) order or two for one robot in one tick) throw
/// InputError naming line, column and field; whether the schedule is legal
/// is the checker's business (sim::check_schedule), not the reader's.
Schedule parse_schedule(std::string_view text, const std::string& source);
/// Reads and parses a schedule file ("-" is standard input), refusing files
/// over limits::kMaxScheduleBytes.
Schedule read_schedule(const std::string& path);

}  // namespace termes

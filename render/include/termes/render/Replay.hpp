#pragma once
#include <cstdint>
#include <string>
#include <string_view>

#include "termes/core/Schedule.hpp"

namespace termes::render {

/// Largest schedule replay_html() embeds: events and workspace cells.
inline constexpr int64_t kMaxReplayEvents = int64_t{1} << 22;
inline constexpr int64_t kMaxReplayCells = int64_t{1} << 18;

/// One self-contained HTML page that replays a schedule tick by tick: inline
/// CSS and script, the schedule embedded as its termes-schedule/1 JSON, no
/// network access, works from a file:// URL. It shows the workspace top-down
/// (cells shaded by height, with the height written in when they are large
/// enough; blocks above the goal height in the ramp colour) and the robots
/// coloured by id (a square on a robot that carries a block), with a
/// play/pause button, a slider over ticks 0..makespan and counters.
///
/// Stable ids for programs that drive it: #play, #slider, #prev, #next,
/// #speed, #tick, #ops (operations done by the tick shown), #ops-total,
/// #makespan, #on-grid, #view (the SVG), and in it `rect.cell[data-r][data-c][data-h]`,
/// `text.height-label`, `g.robot#robot-K[data-cell][data-carrying]`. The
/// page shows the state after the events of ticks 0..tick-1, as
/// scene_from_schedule() does; `replay.html#tick=N` opens at tick N.
/// Throws InputError naming `title` past the limits above.
std::string replay_html(const Schedule& schedule, std::string_view title = "schedule");

}  // namespace termes::render

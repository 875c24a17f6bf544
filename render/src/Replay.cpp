#include "termes/render/Replay.hpp"

#include <fmt/format.h>

#include "GridViewScript.hpp"
#include "ReplayPage.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/ScheduleFile.hpp"
#include "termes/render/GridView.hpp"
#include "termes/render/Markup.hpp"

namespace termes::render {

std::string_view grid_view_script() { return {kGridViewScript, kGridViewScript_size}; }

std::string replay_html(const Schedule& schedule, std::string_view title) {
  const std::string name(title);
  if (static_cast<int64_t>(schedule.events.size()) > kMaxReplayEvents)
    throw InputError(name, fmt::format("{} events is too many to replay in a page (limit {})",
                                       schedule.events.size(), kMaxReplayEvents));
  if (int64_t{schedule.workspace.cells()} > kMaxReplayCells)
    throw InputError(
        name, fmt::format("{}x{} cells is too large to replay in a page (limit {})",
                          schedule.workspace.rows, schedule.workspace.cols, kMaxReplayCells));
  std::string page(kReplayPage, kReplayPage_size);
  // Our own script first, so that nothing filled in later can be taken
  // for its marker.
  fill_in(page, "@GRID_VIEW_JS@", grid_view_script());
  fill_in(page, "@TITLE@", markup_escape(title));
  // The JSON holds numbers and action names only, so it cannot close the
  // script element; escaping '<' keeps that true whatever it holds.
  std::string json = format_schedule(schedule);
  fill_in(json, "<", "\\u003c");
  fill_in(page, "@SCHEDULE_JSON@", json);
  return page;
}

}  // namespace termes::render

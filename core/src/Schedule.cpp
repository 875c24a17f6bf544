#include "termes/core/Schedule.hpp"

#include <algorithm>
#include <array>

namespace termes {

namespace {
// Indexed by RobotAction; the file format's spelling.
constexpr std::array<std::string_view, 5> kActionNames = {"enter", "move", "place", "remove",
                                                          "exit"};
}  // namespace

std::string_view action_name(RobotAction action) {
  const auto i = static_cast<size_t>(action);
  return i < kActionNames.size() ? kActionNames[i] : "?";
}

std::optional<RobotAction> parse_action_name(std::string_view name) {
  for (size_t i = 0; i < kActionNames.size(); ++i)
    if (kActionNames[i] == name) return static_cast<RobotAction>(i);
  return std::nullopt;
}

int64_t Schedule::operations() const {
  return std::count_if(events.begin(), events.end(),
                       [](const ScheduleEvent& e) { return is_block_action(e.action); });
}

}  // namespace termes

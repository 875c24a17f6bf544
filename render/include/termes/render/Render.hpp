#pragma once
// termes::render: everything the command line needs.
#include <cstdint>
#include <optional>
#include <string>

#include "termes/render/Replay.hpp"
#include "termes/render/Scene.hpp"
#include "termes/render/Svg.hpp"

namespace termes::render {

/// `termes render INPUT [--at STEP] -o OUTPUT`. INPUT is a structure file, a
/// termes-plan/1 or a termes-schedule/1 file, told apart by content (JSON
/// with a "format" of one of those, else a structure); "-" reads standard
/// input. `at` is the number of plan actions, or the schedule tick, to show
/// the state after; structures take none. OUTPUT ending in .svg gets the SVG,
/// .png a PNG of it; "-" writes the SVG to standard output. Prints one
/// summary line (unless the SVG goes to standard output) and returns 0;
/// bad input, a bad `at` or an unwritable output throw InputError.
int run_render(const std::string& input, std::optional<int64_t> at, const std::string& output);

/// `termes replay SCHEDULE -o OUTPUT.html`: writes replay_html() of the
/// schedule ("-" reads standard input; OUTPUT "-" is standard output).
/// Prints one summary line (unless the page goes to standard output) and
/// returns 0; bad input or an unwritable output throw InputError.
int run_replay(const std::string& schedule, const std::string& output);

}  // namespace termes::render

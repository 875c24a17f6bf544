// The command-line entry points: read any of the three inputs, draw, write.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/core/JsonCursor.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/PlanFile.hpp"
#include "termes/core/ScheduleFile.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/render/Render.hpp"

namespace termes::render {

namespace {

std::string display_name(const std::string& path) {
  if (path == "-") return "<stdin>";
  return std::filesystem::path(path).filename().string();
}

bool ends_with(const std::string& s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  std::string tail = s.substr(s.size() - suffix.size());
  for (char& ch : tail) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return tail == suffix;
}

void write_text(const std::string& text, const std::string& path) {
  if (path == "-") {
    std::cout.write(text.data(), static_cast<std::streamsize>(text.size()));
    std::cout.flush();
    return;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, fmt::format("cannot write: {}", std::strerror(errno)));
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw InputError(path, fmt::format("cannot write: {}", std::strerror(errno)));
}

// The value of the top-level "format" key of a JSON document, read with the
// project's own cursor (every other value is skipped unread).
std::string json_format(std::string_view text, const std::string& source) {
  JsonCursor json(text, source);
  json.begin_object();
  std::string key;
  while (json.next_key(key)) {
    if (key == "format") return json.read_string();
    json.skip_value();
  }
  throw InputError(source,
                   "JSON without a \"format\"; expected a termes-plan/1 or "
                   "termes-schedule/1 file, or a structure file");
}

Scene read_scene(const std::string& input, std::optional<int64_t> at) {
  const std::string source = input == "-" ? "<stdin>" : input;
  const std::string text =
      read_file_limited(input, std::max(limits::kMaxPlanBytes, limits::kMaxScheduleBytes));
  const size_t first = text.find_first_not_of(" \t\r\n");
  const std::string name = display_name(input);
  if (first != std::string::npos && text[first] == '{') {
    const std::string format = json_format(text, source);
    if (format == kPlanFormat) return scene_from_plan(parse_plan(text, source), at, name);
    if (format == kScheduleFormat)
      return scene_from_schedule(parse_schedule(text, source), at, name);
    throw InputError(source, fmt::format("unsupported format \"{}\", expected \"{}\" or \"{}\"",
                                         format, kPlanFormat, kScheduleFormat));
  }
  if (static_cast<int64_t>(text.size()) > limits::kMaxStructureBytes)
    throw InputError(source, fmt::format("{} bytes, larger than the limit of {} bytes for a "
                                         "structure file",
                                         text.size(), limits::kMaxStructureBytes));
  if (at) throw InputError(source, "--at needs a plan or a schedule; this is a structure file");
  return scene_from_structure(parse_structure(text, source), name);
}

}  // namespace

void check_picture_path(const std::string& path) {
  if (!ends_with(path, ".png") && !ends_with(path, ".svg") && path != "-")
    throw InputError(path, "unknown picture format; the output must end in .svg or .png");
}

void write_picture(const std::string& svg, const std::string& path) {
  check_picture_path(path);
  if (ends_with(path, ".png"))
    write_png(svg, path);
  else
    write_text(svg, path);
}

int run_render(const std::string& input, std::optional<int64_t> at, const std::string& output) {
  check_picture_path(output);  // before the work, not after
  const Scene scene = read_scene(input, at);
  write_picture(render_svg(scene), output);
  if (output != "-") {
    const char* kinds[] = {"structure", "plan", "schedule"};
    fmt::print("rendered {} {}: {}x{} cells, blocks={} temporary={} step={} of {} -> {}\n",
               kinds[static_cast<int>(scene.kind)], scene.name, scene.rows(), scene.cols(),
               sum_of_heights(scene.heights), scene.temporary_blocks(), scene.step, scene.steps,
               output);
  }
  return 0;
}

int run_replay(const std::string& schedule_path, const std::string& output) {
  const Schedule schedule = read_schedule(schedule_path);
  const std::string page = replay_html(schedule, display_name(schedule_path));
  write_text(page, output);
  if (output != "-")
    fmt::print("replay {}: ticks={} operations={} robots={} events={} -> {} ({} bytes)\n",
               display_name(schedule_path), schedule.makespan, schedule.operations(),
               schedule.robots, schedule.events.size(), output, page.size());
  return 0;
}

}  // namespace termes::render

#include "termes/world_node/WorldStateFile.hpp"

#include <array>
#include <cerrno>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/core/JsonCursor.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/PlanFile.hpp"

namespace termes::world_node {

void save_world_state(const WorldStateFile& s, const std::string& path) {
  const Grid g = grid_of(s.heights);
  std::string out = fmt::format("{{\"format\":\"{}\",\"heights\":", kWorldStateFormat);
  append_matrix_json(out, s.heights);
  out += fmt::format(",\"tick\":{},\"version\":{},\"rejected\":{},\"robots\":[", s.tick, s.version,
                     s.rejected);
  for (size_t i = 0; i < s.robots.size(); ++i) {
    const dds::WorldRobot& r = s.robots[i];
    out += fmt::format("{}[{},{},{},{},{}]", i ? "," : "", r.robot, r.cell < 0 ? -1 : g.row(r.cell),
                       r.cell < 0 ? -1 : g.col(r.cell), r.carrying ? 1 : 0, r.sequence);
  }
  out += "]";
  if (!s.changes.empty()) {
    out += ",\"changes\":[";
    for (size_t i = 0; i < s.changes.size(); ++i)
      out += fmt::format("{}{}", i ? "," : "", s.changes[i]);
    out += "]";
  }
  if (s.journal_bytes > 0) out += fmt::format(",\"journal_bytes\":{}", s.journal_bytes);
  if (s.last_change)
    out +=
        fmt::format(",\"last_change\":[{},{},{},{}]", s.last_change->robot,
                    g.row(s.last_change->cell), g.col(s.last_change->cell), s.last_change->delta);
  out += "}\n";
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(tmp, std::strerror(errno));
  size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::write(fd, out.data() + done, out.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw InputError(tmp, why);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) throw InputError(tmp, std::strerror(errno));
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw InputError(path, std::strerror(errno));
  // The rename is durable only once the directory entry is on the disk too.
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

WorldStateFile load_world_state(const std::string& path) {
  const std::string text = read_file_limited(path, limits::kMaxPlanBytes);
  JsonCursor json(text, path);
  WorldStateFile s;
  bool have_heights = false, have_format = false;
  struct RawRobot {
    int64_t id, row, col, carrying, sequence;
  };
  std::vector<RawRobot> raw;
  std::optional<std::array<int64_t, 4>> raw_change;
  std::string key;
  json.begin_object();
  while (json.next_key(key)) {
    if (key == "format") {
      if (json.read_string() != kWorldStateFormat)
        json.fail(fmt::format("expected \"{}\"", kWorldStateFormat));
      have_format = true;
    } else if (key == "heights") {
      s.heights = read_matrix_json(json);
      have_heights = true;
    } else if (key == "tick") {
      s.tick = json.read_int(0, limits::kMaxMakespan);
    } else if (key == "version") {
      s.version = static_cast<uint64_t>(json.read_int(0, INT64_MAX));
    } else if (key == "rejected") {
      s.rejected = static_cast<uint64_t>(json.read_int(0, INT64_MAX));
    } else if (key == "last_change") {
      json.begin_array();
      std::array<int64_t, 4> c{};
      const int64_t lo[] = {0, 0, 0, -1};
      const int64_t hi[] = {limits::kMaxRobots - 1, limits::kMaxInputSide * 4,
                            limits::kMaxInputSide * 4, 1};
      for (size_t f = 0; f < c.size(); ++f) {
        if (!json.next_item()) json.fail("a change is [robot, row, col, delta]");
        c[f] = json.read_int(lo[f], hi[f]);
      }
      if (json.next_item()) json.fail("a change is [robot, row, col, delta]");
      raw_change = c;
    } else if (key == "journal_bytes") {
      s.journal_bytes = static_cast<uint64_t>(json.read_int(0, INT64_MAX));
    } else if (key == "changes") {
      json.begin_array();
      while (json.next_item())
        s.changes.push_back(static_cast<uint32_t>(json.read_int(0, UINT32_MAX)));
    } else if (key == "robots") {
      json.begin_array();
      while (json.next_item()) {
        json.begin_array();
        RawRobot r{};
        int64_t* fields[] = {&r.id, &r.row, &r.col, &r.carrying, &r.sequence};
        const int64_t lo[] = {0, -1, -1, 0, 0};
        const int64_t hi[] = {limits::kMaxRobots - 1, limits::kMaxInputSide * 4,
                              limits::kMaxInputSide * 4, 1, INT64_MAX};
        for (int f = 0; f < 5; ++f) {
          if (!json.next_item()) json.fail("a robot is [id, row, col, carrying, sequence]");
          *fields[f] = json.read_int(lo[f], hi[f]);
        }
        if (json.next_item()) json.fail("a robot is [id, row, col, carrying, sequence]");
        raw.push_back(r);
      }
    } else {
      json.skip_value();
    }
  }
  json.expect_end();
  if (!have_format) throw InputError(path, "missing \"format\"");
  if (!have_heights) throw InputError(path, "missing \"heights\"");
  const Grid g = grid_of(s.heights);
  if (!s.changes.empty() && static_cast<int64_t>(s.changes.size()) != g.cells())
    throw InputError(path, "\"changes\" does not have one count per cell");
  if (raw_change) {
    const auto& c = *raw_change;
    if (!g.contains(static_cast<int32_t>(c[1]), static_cast<int32_t>(c[2])) || c[3] == 0)
      throw InputError(
          path, fmt::format("last_change ({}, {}) delta {} does not fit the {}x{} world", c[1],
                            c[2], c[3], g.rows, g.cols));
    s.last_change = dds::WorldChange{
        static_cast<int32_t>(c[0]), g.index(static_cast<int32_t>(c[1]), static_cast<int32_t>(c[2])),
        static_cast<int32_t>(c[3])};
  }
  for (const RawRobot& r : raw) {
    dds::WorldRobot w;
    w.robot = static_cast<int32_t>(r.id);
    if (r.row >= 0 || r.col >= 0) {
      if (!g.contains(static_cast<int32_t>(r.row), static_cast<int32_t>(r.col)))
        throw InputError(path, fmt::format("robot {} stands on ({}, {}), outside the {}x{} world",
                                           r.id, r.row, r.col, g.rows, g.cols));
      w.cell = g.index(static_cast<int32_t>(r.row), static_cast<int32_t>(r.col));
    }
    w.carrying = r.carrying != 0;
    w.sequence = static_cast<uint64_t>(r.sequence);
    s.robots.push_back(w);
  }
  return s;
}

}  // namespace termes::world_node

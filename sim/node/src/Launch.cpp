#include "termes/world_node/Launch.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include "termes/dds/Convert.hpp"
#include "termes/dds/Participant.hpp"

namespace termes::world_node {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

struct Child {
  std::string name;
  pid_t pid = -1;
  std::string out;            ///< file its stdout goes to; empty = inherited
  std::optional<int> status;  ///< exit status once reaped (128 + signal if killed)
};

/// fork + exec of `self` with `args`; the child dies with its parent.
pid_t spawn(const std::string& self, const std::vector<std::string>& args, const std::string& out) {
  std::vector<std::string> argv_s = {self};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  // The child: only async-signal-safe calls until exec.
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (!out.empty()) {
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::close(fd);
    }
  }
  ::execv(self.c_str(), argv.data());
  _exit(127);
}

int decode_status(int wstatus) {
  if (WIFEXITED(wstatus)) return WEXITSTATUS(wstatus);
  if (WIFSIGNALED(wstatus)) return 128 + WTERMSIG(wstatus);
  return 1;
}

/// Reaps `c` if it has exited; true if it has.
bool reap(Child& c, bool block = false) {
  if (c.status) return true;
  int ws = 0;
  const pid_t r = ::waitpid(c.pid, &ws, block ? 0 : WNOHANG);
  if (r == c.pid) {
    c.status = decode_status(ws);
    return true;
  }
  if (r < 0 && errno == ECHILD) {
    c.status = 1;
    return true;
  }
  return false;
}

void teardown(std::vector<Child>& children, double grace_seconds) {
  for (Child& c : children)
    if (!reap(c)) ::kill(c.pid, SIGTERM);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(grace_seconds));
  while (Clock::now() < deadline &&
         !std::all_of(children.begin(), children.end(), [](Child& c) { return reap(c); }))
    std::this_thread::sleep_for(20ms);
  for (Child& c : children)
    if (!reap(c)) {
      fmt::print(stderr, "termes launch: {} ignored SIGTERM; SIGKILL\n", c.name);
      ::kill(c.pid, SIGKILL);
      reap(c, true);
    }
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// The last line of `text` that starts with `prefix`.
std::string line_starting(const std::string& text, const std::string& prefix) {
  std::string found, line;
  std::istringstream in(text);
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) found = line;
  return found;
}

/// "name: k=v k=v" as a JSON object, numbers bare and the rest quoted.
std::string key_values_json(const std::string& line) {
  std::string out = "{";
  std::istringstream in(line.substr(line.find(':') == std::string::npos ? 0 : line.find(':') + 1));
  std::string kv;
  bool first = true;
  while (in >> kv) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) continue;
    const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
    char* end = nullptr;
    std::strtod(v.c_str(), &end);
    const bool number = !v.empty() && end == v.c_str() + v.size();
    out += fmt::format("{}\"{}\":{}", first ? "" : ",", k, number ? v : "\"" + v + "\"");
    first = false;
  }
  return out + "}";
}

/// Whether any live process maps or holds `path` open.
bool in_use(const fs::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  for (const auto& proc : fs::directory_iterator("/proc", ec)) {
    const std::string pid = proc.path().filename().string();
    if (pid.empty() || !std::all_of(pid.begin(), pid.end(), ::isdigit)) continue;
    std::ifstream maps(proc.path() / "maps");
    std::string line;
    while (std::getline(maps, line))
      if (line.find(name) != std::string::npos) return true;
    std::error_code fd_ec;
    for (const auto& fd : fs::directory_iterator(proc.path() / "fd", fd_ec)) {
      std::error_code link_ec;
      if (fs::read_symlink(fd.path(), link_ec) == path) return true;
    }
  }
  return false;
}

/// Runs deploy/security/make-certs.sh for this launch's robots and agents
/// into `dir`, its output on stderr. Returns its exit status.
int make_certs(const std::string& script, const std::string& dir, int32_t robots, int32_t agents) {
  std::vector<std::string> args = {"/bin/bash", script, dir};
  args.insert(args.end(), {"--robots", std::to_string(robots), "--agents", std::to_string(agents)});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(STDERR_FILENO, STDOUT_FILENO);  // keep stdout for the summary
    ::execv(argv[0], argv.data());
    _exit(127);
  }
  int ws = 0;
  if (pid < 0 || ::waitpid(pid, &ws, 0) != pid) return 127;
  return decode_status(ws);
}

}  // namespace

int clean_fastdds_shm() {
  // The tool knows Fast DDS's lock protocol; prefer it.
  for (const char* dir : {"/usr/bin", "/usr/local/bin"}) {
    const std::string tool = std::string(dir) + "/fastdds";
    if (::access(tool.c_str(), X_OK) != 0) continue;
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0) {
        ::dup2(null, STDOUT_FILENO);
        ::dup2(null, STDERR_FILENO);
      }
      ::execl(tool.c_str(), tool.c_str(), "shm", "clean", static_cast<char*>(nullptr));
      _exit(127);
    }
    int ws = 0;
    if (pid > 0 && ::waitpid(pid, &ws, 0) == pid && WIFEXITED(ws) && WEXITSTATUS(ws) == 0) return 0;
  }
  int removed = 0;
  std::error_code ec;
  for (const auto& f : fs::directory_iterator("/dev/shm", ec)) {
    const std::string n = f.path().filename().string();
    if (n.rfind("fastrtps_", 0) != 0 && n.rfind("sem.fastrtps_", 0) != 0) continue;
    if (in_use(f.path())) continue;
    std::error_code rm_ec;
    if (fs::remove(f.path(), rm_ec)) ++removed;
  }
  return removed;
}

int run_launch(const LaunchOptions& o, const std::string& self) {
  if (o.robots < 1 || o.agents < 0 || o.time_scale < 0) {
    fmt::print(stderr,
               "termes launch: --robots must be at least 1, --agents and --time-scale "
               "at least 0\n");
    return 2;
  }
  dds::install_stop_handlers();
  const int32_t agents = std::min(o.robots, o.agents > 0 ? o.agents : std::min(o.robots, 8));
  clean_fastdds_shm();
  char dir_template[] = "/tmp/termes-launch-XXXXXX";
  if (::mkdtemp(dir_template) == nullptr) {
    fmt::print(stderr, "termes launch: cannot make a temporary directory: {}\n",
               std::strerror(errno));
    return 3;
  }
  const std::string dir = dir_template;
  const auto robots_of_agent = [&](int32_t a) {
    return o.robots / agents + (a < o.robots % agents ? 1 : 0);
  };
  // DDS Security: every node gets --security-dir. Without a folder, a fresh
  // CA and identities for exactly this launch, made here and gone with it.
  std::string security_dir = o.node.security_dir;
  if (o.secure || !security_dir.empty()) {
    if (security_dir.empty()) {
      security_dir = dir + "/security";
      const std::string script = o.make_certs.empty() ? TERMES_MAKE_CERTS : o.make_certs;
      if (const int made = make_certs(script, security_dir, o.robots, agents); made != 0) {
        fmt::print(stderr, "termes launch: {} failed (status {})\n", script, made);
        std::error_code ec;
        fs::remove_all(dir, ec);
        return made == 2 ? 2 : 3;
      }
    }
    security_dir = fs::absolute(security_dir).string();
    std::vector<std::string> identities = {"world", "coordinator"};
    for (int32_t a = 0, first = 0; a < agents; first += robots_of_agent(a), ++a)
      identities.push_back(dds::agent_identity(first, robots_of_agent(a)));
    for (const std::string& id : identities) {
      const std::string bad =
          dds::unreadable_security_file(dds::security_files_in(security_dir, id));
      if (bad.empty()) continue;
      fmt::print(stderr,
                 "termes launch: identity {}: cannot read {}; make the files with "
                 "deploy/security/make-certs.sh {} --robots {} --agents {}\n",
                 id, bad, security_dir, o.robots, agents);
      std::error_code ec;
      fs::remove_all(dir, ec);
      return 2;
    }
  }
  std::vector<std::string> common = {"--domain", std::to_string(o.node.domain), "--profile",
                                     o.node.profile};
  if (!security_dir.empty()) common.insert(common.end(), {"--security-dir", security_dir});
  if (o.node.max_seconds > 0)
    common.insert(common.end(), {"--max-seconds", fmt::format("{}", o.node.max_seconds)});
  if (!o.node.partition.empty()) common.insert(common.end(), {"--partition", o.node.partition});
  const auto with = [&](std::vector<std::string> args) {
    args.insert(args.end(), common.begin(), common.end());
    return args;
  };

  std::vector<Child> children;
  children.push_back({"world", -1, dir + "/world.out", {}});
  children.back().pid = spawn(self, with({"world", o.input}), children.back().out);
  int32_t next_id = 0;
  for (int32_t a = 0; a < agents; ++a) {
    const int32_t count = robots_of_agent(a);
    children.push_back({fmt::format("agent {}", a), -1, "", {}});
    children.back().pid =
        spawn(self,
              with({"agent", "--id", std::to_string(next_id), "--count", std::to_string(count),
                    "--time-scale", fmt::format("{}", o.time_scale)}),
              "");
    next_id += count;
  }
  std::vector<std::string> coordinator_args = {"coordinator", o.input};
  coordinator_args.insert(coordinator_args.end(), o.coordinator_args.begin(),
                          o.coordinator_args.end());
  // The live dashboard. Its token goes by the environment (as
  // dashboard::kTokenVariable), which ps does not show; the coordinator is
  // the last child started, so no other node inherits it.
  if (!o.http.empty()) coordinator_args.insert(coordinator_args.end(), {"--http", o.http});
  if (!o.http_token.empty()) ::setenv("TERMES_HTTP_TOKEN", o.http_token.c_str(), 1);
  children.push_back({"coordinator", -1, dir + "/coordinator.out", {}});
  children.back().pid = spawn(self, with(coordinator_args), children.back().out);
  Child* coordinator = &children.back();
  for (const Child& c : children)
    if (c.pid < 0) {
      fmt::print(stderr, "termes launch: cannot start {}: {}\n", c.name, std::strerror(errno));
      teardown(children, 0);
      return 3;
    }

  // A progress line for a person watching; nothing when stdout is a file.
  std::unique_ptr<dds::Participant> watcher;
  std::optional<dds::Reader<dds::wire::BuildProgress_>> progress;
  if (::isatty(STDOUT_FILENO)) {
    try {
      dds::route_fastdds_log_to_stderr();
      dds::NodeOptions watch = o.node;
      if (!security_dir.empty()) {
        watch.security_dir = security_dir;
        watch.identity = "observer";  // reads progress, writes nothing
      }
      watcher =
          std::make_unique<dds::Participant>(dds::participant_options(watch, "termes launch"));
      progress.emplace(watcher->reader<dds::wire::BuildProgress_>());
    } catch (const std::exception& e) {
      fmt::print(stderr, "termes launch: no progress line: {}\n", e.what());
    }
  }
  bool interrupted = false, shown = false;
  std::optional<int> world_failed;
  const dds::RunBound bound(o.node.max_seconds > 0 ? o.node.max_seconds + 30 : 0);
  while (!reap(*coordinator)) {
    if (dds::stop_requested() || bound.expired()) {
      interrupted = true;
      break;
    }
    if (progress) {
      for (const auto& m : progress->take()) {
        const auto p = dds::from_wire(m);
        if (!p) continue;
        fmt::print("\rtermes launch: tick {} operations {}/{} robots {} reassignments {}   ",
                   p->tick, p->operations_done, p->operations_total, p->robots_active,
                   p->reassignments);
        std::fflush(stdout);
        shown = true;
      }
    }
    for (Child& c : children)
      if (&c != coordinator && !c.status && reap(c))
        fmt::print(stderr, "termes launch: {} exited early (status {})\n", c.name, *c.status);
    if (children.front().status) {  // no world, no build
      world_failed = *children.front().status == 0 ? 3 : *children.front().status;
      break;
    }
    std::this_thread::sleep_for(50ms);
  }
  if (shown) fmt::print("\n");
  progress.reset();
  watcher.reset();
  teardown(children, o.grace_seconds);
  clean_fastdds_shm();

  const std::string coordinator_line = line_starting(slurp(coordinator->out), "coordinator:");
  const std::string world_line = line_starting(slurp(children.front().out), "world:");
  std::error_code ec;
  fs::remove_all(dir, ec);
  const int status = interrupted    ? 4
                     : world_failed ? *world_failed
                                    : coordinator->status.value_or(1);
  if (o.json) {
    fmt::print("{{\"status\":{},\"coordinator\":{},\"world\":{}}}\n", status,
               key_values_json(coordinator_line), key_values_json(world_line));
  } else {
    if (!coordinator_line.empty()) fmt::print("{}\n", coordinator_line);
    if (!world_line.empty()) fmt::print("{}\n", world_line);
  }
  if (interrupted) fmt::print(stderr, "termes launch: interrupted; the fleet is down\n");
  return status;
}

}  // namespace termes::world_node

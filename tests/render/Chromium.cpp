#include "Chromium.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace termes::test {

namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

// A pipe whose ends sit at fd 10 or above, close-on-exec, so that placing
// them at 3 and 4 in the child can never clobber one another.
void high_pipe(int fds[2]) {
  int raw[2];
  if (pipe(raw) != 0) fail("pipe");
  for (int i = 0; i < 2; ++i) {
    fds[i] = fcntl(raw[i], F_DUPFD_CLOEXEC, 10);
    if (fds[i] < 0) fail("fcntl");
    close(raw[i]);
  }
}

}  // namespace

std::optional<std::string> Chromium::find() {
  if (const char* env = std::getenv("TERMES_CHROMIUM"); env && *env) {
    if (access(env, X_OK) == 0) return std::string(env);
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  std::vector<std::string> all;
  while (std::getline(dirs, dir, ':')) all.push_back(dir);
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
    for (const std::string& d : all) {
      const std::string candidate = d + "/" + name;
      if (access(candidate.c_str(), X_OK) == 0) return candidate;
    }
  return std::nullopt;
}

Chromium::Chromium(const std::string& binary, const std::string& resolver_rules) {
  signal(SIGPIPE, SIG_IGN);  // a browser that died must fail the test, not kill it
  std::string tmpl = (std::filesystem::temp_directory_path() / "termes-chromium-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) fail("mkdtemp");
  profile_ = tmpl;
  int to[2], from[2];
  high_pipe(to);
  high_pipe(from);
  const std::string log = (profile_ / "chromium.log").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_adddup2(&actions, to[0], 3);
  posix_spawn_file_actions_adddup2(&actions, from[1], 4);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);  // its own group: we end all of it
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<std::string> args = {
      binary, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
      "--no-default-browser-check", "--disable-background-networking", "--disable-component-update",
      "--disable-sync", "--disable-extensions", "--disable-dev-shm-usage", "--mute-audio",
      // Nothing resolves and nothing is proxied anywhere real:
      // a page that tried to fetch would fail, and be seen to.
      "--host-resolver-rules=" + resolver_rules, "--proxy-server=127.0.0.1:9",
      "--window-size=1280,900", "--user-data-dir=" + profile_.string(), "--remote-debugging-pipe",
      "about:blank"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = posix_spawn(&pid_, binary.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  close(to[0]);
  close(from[1]);
  to_browser_ = to[1];
  from_browser_ = from[0];
  if (rc != 0) {
    errno = rc;
    fail("cannot start " + binary);
  }
}

Chromium::~Chromium() {
  if (pid_ > 0) {
    try {
      json close = {{"id", next_id_++}, {"method", "Browser.close"}};
      const std::string text = close.dump() + '\0';
      [[maybe_unused]] const auto n = write(to_browser_, text.data(), text.size());
    } catch (...) {
    }
    close(to_browser_);  // the browser also quits when its pipe closes
    // Wait for it to quit without reaping it, so that its process group id
    // stays ours while we end whatever of the group is left, then reap it.
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    for (;;) {
      siginfo_t info{};
      if (waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) != 0 ||
          info.si_pid == pid_ || Clock::now() > deadline)
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(-pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  if (from_browser_ >= 0) close(from_browser_);
  std::error_code ec;
  std::filesystem::remove_all(profile_, ec);
}

std::string Chromium::log_tail() const {
  std::ifstream in(profile_ / "chromium.log");
  std::stringstream all;
  all << in.rdbuf();
  const std::string text = all.str();
  return text.size() > 2000 ? text.substr(text.size() - 2000) : text;
}

json Chromium::read_message(Clock::time_point deadline) {
  for (;;) {
    const size_t end = buffer_.find('\0');
    if (end != std::string::npos) {
      json message = json::parse(buffer_.substr(0, end));
      buffer_.erase(0, end + 1);
      return message;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0)
      throw std::runtime_error("no answer from Chromium in time; its log ends:\n" + log_tail());
    pollfd p{from_browser_, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(left));
    if (ready < 0 && errno != EINTR) fail("poll");
    if (ready <= 0) continue;
    char chunk[1 << 16];
    const ssize_t n = read(from_browser_, chunk, sizeof chunk);
    if (n == 0) throw std::runtime_error("Chromium closed its pipe; its log ends:\n" + log_tail());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("read");
    }
    buffer_.append(chunk, static_cast<size_t>(n));
  }
}

json Chromium::call(const std::string& method, const json& params, const std::string& session) {
  const int id = next_id_++;
  json message = {{"id", id}, {"method", method}, {"params", params}};
  if (!session.empty()) message["sessionId"] = session;
  const std::string text = message.dump() + '\0';
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = write(to_browser_, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write to Chromium");
    }
    done += static_cast<size_t>(n);
  }
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    json reply = read_message(deadline);
    if (reply.contains("id")) {
      if (reply["id"] != id) continue;  // an answer to a call that timed out
      if (reply.contains("error"))
        throw std::runtime_error(method + " failed: " + reply["error"].dump());
      return reply["result"];
    }
    events_.push_back(reply);
    pending_.push_back(std::move(reply));
  }
}

json Chromium::wait_event(const std::string& method, const std::string& session) {
  auto matches = [&](const json& e) {
    return e.value("method", "") == method && e.value("sessionId", "") == session;
  };
  for (auto it = pending_.begin(); it != pending_.end(); ++it)
    if (matches(*it)) {
      json params = (*it)["params"];
      pending_.erase(it);
      return params;
    }
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    json e = read_message(deadline);
    if (e.contains("id")) continue;
    events_.push_back(e);
    if (matches(e)) return e["params"];
    pending_.push_back(std::move(e));
  }
}

std::string Chromium::open(const std::string& url) {
  const std::string target = call("Target.createTarget", {{"url", "about:blank"}})["targetId"];
  const std::string session =
      call("Target.attachToTarget", {{"targetId", target}, {"flatten", true}})["sessionId"];
  for (const char* domain : {"Page.enable", "Runtime.enable", "Network.enable", "Log.enable"})
    call(domain, json::object(), session);
  const json nav = call("Page.navigate", {{"url", url}}, session);
  if (nav.contains("errorText")) throw std::runtime_error("cannot open " + url + ": " + nav.dump());
  wait_event("Page.loadEventFired", session);
  return session;
}

json Chromium::evaluate(const std::string& session, const std::string& expression) {
  const json r =
      call("Runtime.evaluate",
           {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", true}}, session);
  if (r.contains("exceptionDetails"))
    throw std::runtime_error("script failed: " + r["exceptionDetails"].dump());
  return r["result"].value("value", json());
}

}  // namespace termes::test

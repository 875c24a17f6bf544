#pragma once
// Headless Chromium driven over the DevTools protocol on a pipe
// (--remote-debugging-pipe: commands on fd 3, replies on fd 4, each JSON
// message ended by a NUL). No ports, no network: the browser is started with
// a fresh profile and with every name resolving to nothing.
#include <sys/types.h>

#include <chrono>
#include <deque>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace termes::test {

class Chromium {
 public:
  /// The browser to run: $TERMES_CHROMIUM, else chromium (or chromium-browser,
  /// google-chrome) on the PATH; nullopt when there is none.
  static std::optional<std::string> find();

  /// `resolver_rules` is Chromium's --host-resolver-rules: by default every
  /// name, IP literals included, resolves to nothing; the dashboard's tests
  /// add ", EXCLUDE 127.0.0.1" to reach their loopback server.
  explicit Chromium(const std::string& binary,
                    const std::string& resolver_rules = "MAP * ~NOTFOUND");
  ~Chromium();
  Chromium(const Chromium&) = delete;
  Chromium& operator=(const Chromium&) = delete;

  /// Sends a command (to a page session when `session` is not empty) and
  /// waits for its result; a protocol error or a timeout throws.
  nlohmann::json call(const std::string& method,
                      const nlohmann::json& params = nlohmann::json::object(),
                      const std::string& session = "");
  /// Waits for the event `method` of `session`, consuming it.
  nlohmann::json wait_event(const std::string& method, const std::string& session);
  /// Every event received so far, in order.
  const std::vector<nlohmann::json>& events() const { return events_; }
  /// The end of the browser's own log, for failure messages.
  std::string log_tail() const;

  /// Opens `url` in a new tab with the Page, Runtime, Network and Log
  /// domains on, and waits for its load event. Returns the session id.
  std::string open(const std::string& url);
  /// Evaluates a JavaScript expression in the page and returns its value.
  nlohmann::json evaluate(const std::string& session, const std::string& expression);

  std::chrono::seconds timeout{30};

 private:
  nlohmann::json read_message(std::chrono::steady_clock::time_point deadline);

  pid_t pid_ = -1;
  int to_browser_ = -1;
  int from_browser_ = -1;
  std::filesystem::path profile_;
  std::string buffer_;
  int next_id_ = 1;
  std::deque<nlohmann::json> pending_;  ///< events not yet waited for
  std::vector<nlohmann::json> events_;
};

}  // namespace termes::test

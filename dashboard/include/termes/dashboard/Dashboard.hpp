#pragma once
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>

#include <nlohmann/json.hpp>

/// The live dashboard's web server: plain C++ over Boost.Beast, with no
/// middleware in it. A node pushes JSON snapshots and events into it and
/// registers the commands it accepts; the server serves the page, the
/// state and a server-sent-event stream on a thread of its own.
namespace termes::dashboard {

namespace detail {
struct ServerCore;
}

/// Where the dashboard listens.
struct HttpAddress {
  std::string host = "127.0.0.1";  ///< a numeric IPv4 or IPv6 address
  uint16_t port = 0;               ///< 0: any free port

  /// "127.0.0.1:8080", or "[::1]:8080".
  std::string to_string() const;
};

/// Parses the value of --http: "PORT", "HOST:PORT" or "[IPV6]:PORT", where
/// HOST is a numeric address or "localhost" (127.0.0.1) and PORT is
/// 0..65535 (0: any free port). Throws std::invalid_argument with a
/// one-line reason for anything else.
HttpAddress parse_http_address(std::string_view text);

/// The environment variable that holds the dashboard's token when no
/// --http-token is given.
inline constexpr const char* kTokenVariable = "TERMES_HTTP_TOKEN";

/// `option` if it is not empty, else $TERMES_HTTP_TOKEN, else "".
std::string token_from(std::string_view option);

/// Settings of a DashboardServer.
struct DashboardOptions {
  HttpAddress address;
  /// The bearer token that state-changing requests must carry. Empty: every
  /// such request is refused (403), whatever it carries.
  std::string token;
  std::string title = "termes";               ///< shown in the page's heading
  std::size_t max_request_bytes = 64 * 1024;  ///< header or body; larger gets 413
  int max_streams = 16;                       ///< concurrent event streams; more gets 503
  int max_connections = 64;                   ///< concurrent connections; more are closed
  std::size_t max_events = 200;               ///< events kept for the page, newest last
  std::chrono::seconds idle_timeout{30};      ///< to send a whole request, or to read a write
  std::chrono::seconds keepalive{15};         ///< comment lines on an idle event stream
};

/// What a command handler throws to refuse a request it understood (the
/// client gets 409 and the message).
class CommandRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A state-changing command, POST /api/NAME: runs on the server's thread
/// with the request's JSON body (null when empty) and returns the JSON
/// reply. It must be thread-safe with respect to the node it controls.
using Command = std::function<nlohmann::json(const nlohmann::json& body)>;

/// Request counters, for logs and tests.
struct DashboardCounters {
  uint64_t requests = 0;      ///< requests answered, any status
  uint64_t bad_requests = 0;  ///< malformed (400) or too large (413)
  uint64_t refused = 0;       ///< writes refused for want of the token (401/403)
  uint64_t commands = 0;      ///< commands that ran
};

/// The live dashboard: an HTTP server on its own io_context thread.
///
/// - GET /           the page (the replay page's grid view, updating live)
/// - GET /api/state  the latest document: {"version":N,"state":{...},"events":[...]}
/// - GET /api/events a text/event-stream of that document (event "state"),
///                   sent on connect and after every publish(); a slow
///                   client skips to the newest rather than queueing
/// - POST /api/NAME  a registered command; needs "Authorization: Bearer TOKEN"
///
/// Thread-safe: publish(), record() and add_command() may be called from
/// any thread. Requests are bounded in size, streams and connections in
/// number; a malformed request is answered 400 and logged to stderr, and the
/// server goes on serving. When bound to a loopback address it answers only
/// requests whose Host is a loopback name (so a web page elsewhere cannot
/// read it through DNS rebinding).
class DashboardServer {
 public:
  /// Binds and starts serving. Throws std::system_error when the address
  /// cannot be bound.
  explicit DashboardServer(DashboardOptions options);
  /// Stops serving and joins the thread; open streams are closed.
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  /// The port it listens on (the chosen one when the address said 0).
  uint16_t port() const;
  /// "http://HOST:PORT/".
  std::string url() const;

  /// Replaces the state (any JSON object the page knows how to draw).
  void publish(nlohmann::json state);
  /// Appends an event (an object with at least "text"); the oldest go past
  /// max_events. It is sent with the next publish().
  void record(nlohmann::json event);
  /// Registers (or replaces) the command POST /api/`name`.
  void add_command(const std::string& name, Command handler);

  /// Waits until every open event stream has sent the latest document, or
  /// `timeout` passes; true if they all have.
  bool flush(std::chrono::milliseconds timeout);

  DashboardCounters counters() const;

 private:
  std::shared_ptr<detail::ServerCore> impl_;
  std::thread thread_;
};

}  // namespace termes::dashboard

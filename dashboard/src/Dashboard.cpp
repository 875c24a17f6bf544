#include "termes/dashboard/Dashboard.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "DashboardPage.hpp"
#include "termes/render/GridView.hpp"
#include "termes/render/Markup.hpp"

namespace termes::dashboard {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using json = nlohmann::json;
using error_code = boost::system::error_code;

// ---- addresses and tokens ----

std::string HttpAddress::to_string() const {
  return host.find(':') != std::string::npos ? fmt::format("[{}]:{}", host, port)
                                             : fmt::format("{}:{}", host, port);
}

HttpAddress parse_http_address(std::string_view text) {
  const std::string shown(text);
  HttpAddress a;
  if (text.find("://") != std::string_view::npos)
    throw std::invalid_argument(
        fmt::format("\"{}\": give HOST:PORT without a scheme, e.g. 127.0.0.1:8080", shown));
  std::string_view host, port = text;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string_view::npos || close + 1 >= text.size() || text[close + 1] != ':')
      throw std::invalid_argument(
          fmt::format("\"{}\": expected [IPV6]:PORT, e.g. [::1]:8080", shown));
    host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else if (const auto colon = text.rfind(':'); colon != std::string_view::npos) {
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (host.find(':') != std::string_view::npos)
      throw std::invalid_argument(
          fmt::format("\"{}\": write an IPv6 address in brackets, e.g. [::1]:8080", shown));
  }
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value > 65535)
    throw std::invalid_argument(fmt::format(
        "\"{}\": the port must be a number from 0 to 65535 (e.g. 127.0.0.1:8080)", shown));
  a.port = static_cast<uint16_t>(value);
  if (host == "localhost") host = "127.0.0.1";
  if (!host.empty()) {
    error_code bad;
    const auto address = asio::ip::make_address(std::string(host), bad);
    if (bad)
      throw std::invalid_argument(
          fmt::format("\"{}\": \"{}\" is not a numeric IP address (or localhost)", shown, host));
    a.host = address.to_string();
  }
  return a;
}

std::string token_from(std::string_view option) {
  if (!option.empty()) return std::string(option);
  const char* env = std::getenv(kTokenVariable);
  return env ? std::string(env) : std::string();
}

namespace {

constexpr int kMaxLoggedBadRequests = 20;

std::string_view view(boost::beast::string_view s) { return {s.data(), s.size()}; }

/// Compares without an early exit, so the time taken says nothing of where
/// a guess went wrong.
bool same_secret(std::string_view a, std::string_view b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::string_view& longer = a.size() >= b.size() ? a : b;
  for (size_t i = 0; i < longer.size(); ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(x ^ y);
  }
  return diff == 0;
}

/// Whether `host` (a Host header, port included) names this machine's
/// loopback interface.
bool loopback_host(std::string_view host) {
  std::string_view name = host;
  if (!name.empty() && name.front() == '[') {
    const auto close = name.find(']');
    if (close == std::string_view::npos) return false;
    name = name.substr(1, close - 1);
  } else if (const auto colon = name.find(':'); colon != std::string_view::npos) {
    name = name.substr(0, colon);
  }
  if (name == "localhost") return true;
  error_code bad;
  const auto address = asio::ip::make_address(std::string(name), bad);
  return !bad && address.is_loopback();
}

bool is_parse_error(const error_code& ec) {
  return ec.category() == http::make_error_code(http::error::bad_method).category();
}

constexpr const char* kContentSecurityPolicy =
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
    "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

}  // namespace

// ---- the server ----

class StreamSession;
class HttpSession;

namespace detail {

/// The server's state, shared by the sessions and the io thread.
struct ServerCore : std::enable_shared_from_this<ServerCore> {
  explicit ServerCore(DashboardOptions o) : options(std::move(o)) {
    page.assign(kDashboardPage, kDashboardPage_size);
    render::fill_in(page, "@GRID_VIEW_JS@", render::grid_view_script());
    render::fill_in(page, "@TITLE@", render::markup_escape(options.title));
    document = std::make_shared<const std::string>(compose());
  }

  // Everything below `mutex` may be touched from any thread under it; the
  // rest only on the io thread.
  DashboardOptions options;
  std::string page;
  bool loopback = true;
  uint16_t port = 0;  // as bound; set before the io thread starts

  mutable std::mutex mutex;
  std::string state_text = "{}";
  std::deque<std::string> events;  // each one dumped
  uint64_t version = 0;
  std::shared_ptr<const std::string> document;
  std::map<std::string, Command> commands;
  DashboardCounters counters;
  int logged_bad = 0;

  int connections = 0;                                // io thread
  std::vector<std::weak_ptr<StreamSession>> streams;  // io thread
  std::vector<std::weak_ptr<HttpSession>> sessions;   // io thread

  asio::io_context io{1};
  tcp::acceptor acceptor{io};

  std::string compose() const {
    std::string out =
        fmt::format("{{\"version\":{},\"state\":{},\"events\":[", version, state_text);
    for (size_t i = 0; i < events.size(); ++i) {
      if (i) out += ',';
      out += events[i];
    }
    return out + "]}";
  }
  std::shared_ptr<const std::string> latest(uint64_t* v = nullptr) const {
    std::lock_guard lock(mutex);
    if (v) *v = version;
    return document;
  }
  void count(uint64_t DashboardCounters::*field) {
    std::lock_guard lock(mutex);
    ++(counters.*field);
  }
  void log_bad(const std::string& what) {
    std::lock_guard lock(mutex);
    ++counters.bad_requests;
    if (logged_bad < kMaxLoggedBadRequests) {
      ++logged_bad;
      fmt::print(stderr, "termes dashboard: {}{}\n", what,
                 logged_bad == kMaxLoggedBadRequests ? " (no more of these will be logged)" : "");
    }
  }

  void accept();
  void notify_streams();
  void shut_down();
  int live_streams() {
    streams.erase(std::remove_if(streams.begin(), streams.end(),
                                 [](const std::weak_ptr<StreamSession>& w) { return w.expired(); }),
                  streams.end());
    return static_cast<int>(streams.size());
  }
};

}  // namespace detail

using detail::ServerCore;

/// One client of /api/events: holds the socket, sends the newest document
/// whenever it is not busy sending, and a comment line when idle.
class StreamSession : public std::enable_shared_from_this<StreamSession> {
 public:
  StreamSession(beast::tcp_stream stream, std::shared_ptr<ServerCore> server)
      : stream_(std::move(stream)), server_(std::move(server)), timer_(stream_.get_executor()) {
    ++server_->connections;
  }
  ~StreamSession() { --server_->connections; }

  void start() {
    out_ =
        "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream; charset=utf-8\r\n"
        "Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n"
        "retry: 1000\n\n";
    append_latest();
    write();
    watch_for_close();
    arm_keepalive();
  }
  void notify() {
    if (writing_ || closed_) return;
    uint64_t v = 0;
    server_->latest(&v);
    if (v == sent_) return;
    append_latest();
    write();
  }
  void close() {
    if (closed_) return;
    closed_ = true;
    error_code ignored;
    timer_.cancel();
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.socket().close(ignored);
  }
  bool caught_up() const {
    uint64_t v = 0;
    server_->latest(&v);
    return closed_ || (!writing_ && v == sent_);
  }

 private:
  void append_latest() {
    const auto doc = server_->latest(&sent_);
    out_ += "event: state\ndata: ";
    out_ += *doc;
    out_ += "\n\n";
  }
  void write() {
    writing_ = true;
    stream_.expires_after(server_->options.idle_timeout);
    asio::async_write(stream_, asio::buffer(out_),
                      [self = shared_from_this()](error_code ec, size_t) {
                        self->writing_ = false;
                        self->out_.clear();
                        if (ec) return self->close();
                        self->stream_.expires_never();
                        self->notify();
                      });
  }
  // Anything the client sends is read and dropped; its end is our end.
  void watch_for_close() {
    stream_.socket().async_read_some(asio::buffer(scratch_),
                                     [self = shared_from_this()](error_code ec, size_t) {
                                       if (ec) return self->close();
                                       self->watch_for_close();
                                     });
  }
  void arm_keepalive() {
    timer_.expires_after(server_->options.keepalive);
    timer_.async_wait([self = shared_from_this()](error_code ec) {
      if (ec || self->closed_) return;
      if (!self->writing_) {
        self->out_ = ": keepalive\n\n";
        self->write();
      }
      self->arm_keepalive();
    });
  }

  beast::tcp_stream stream_;
  std::shared_ptr<ServerCore> server_;
  asio::steady_timer timer_;
  std::string out_;
  char scratch_[512];
  uint64_t sent_ = 0;
  bool writing_ = false;
  bool closed_ = false;
};

/// One HTTP connection: reads requests one at a time (bounded), answers
/// each, and hands the socket to a StreamSession for /api/events.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, std::shared_ptr<ServerCore> server)
      : stream_(std::move(socket)),
        server_(std::move(server)),
        buffer_(2 * server_->options.max_request_bytes + 4096) {
    ++server_->connections;
    error_code ec;
    const auto peer = stream_.socket().remote_endpoint(ec);
    peer_ = ec ? std::string("?") : fmt::format("{}:{}", peer.address().to_string(), peer.port());
  }
  ~HttpSession() { --server_->connections; }

  void read() {
    parser_.emplace();
    parser_->header_limit(static_cast<uint32_t>(server_->options.max_request_bytes));
    parser_->body_limit(server_->options.max_request_bytes);
    stream_.expires_after(server_->options.idle_timeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](error_code ec, size_t) { self->on_read(ec); });
  }
  void close() {
    if (closed_) return;
    closed_ = true;
    error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.socket().close(ignored);
  }

 private:
  using Response = http::response<http::string_body>;

  void on_read(error_code ec) {
    if (ec == http::error::end_of_stream || ec == http::error::partial_message ||
        ec == beast::error::timeout || ec == asio::error::operation_aborted)
      return close();
    if (ec == http::error::body_limit || ec == http::error::header_limit ||
        ec == http::error::buffer_overflow) {
      server_->log_bad(fmt::format("{}: request over {} bytes refused (413)", peer_,
                                   server_->options.max_request_bytes));
      return send(plain(http::status::payload_too_large, "request too large\n", 11), false);
    }
    if (is_parse_error(ec)) {
      server_->log_bad(
          fmt::format("{}: malformed request ({}) refused (400)", peer_, ec.message()));
      return send(plain(http::status::bad_request, "malformed request: " + ec.message() + "\n", 11),
                  false);
    }
    if (ec) return close();
    handle(parser_->release());
  }

  Response plain(http::status status, std::string body, unsigned version, bool is_json = false) {
    Response res{status, version};
    res.set(http::field::server, "termes dashboard");
    res.set(http::field::content_type, is_json ? "application/json" : "text/plain; charset=utf-8");
    res.set(http::field::cache_control, "no-store");
    res.set("X-Content-Type-Options", "nosniff");
    res.body() = std::move(body);
    res.prepare_payload();
    return res;
  }
  Response reply_json(http::status status, const json& body, unsigned version) {
    return plain(status, body.dump() + "\n", version, true);
  }

  void handle(http::request<http::string_body> req) {
    const unsigned version = req.version();
    const bool keep = req.keep_alive();
    const auto respond = [&](Response res) { send(std::move(res), keep); };
    if (server_->loopback && !loopback_host(view(req[http::field::host]))) {
      server_->log_bad(fmt::format("{}: Host \"{}\" is not this machine's loopback (421)", peer_,
                                   std::string(req[http::field::host])));
      return respond(plain(http::status::misdirected_request,
                           "this dashboard answers only to a loopback Host\n", version));
    }
    std::string_view target(req.target().data(), req.target().size());
    if (const auto q = target.find('?'); q != std::string_view::npos) target = target.substr(0, q);
    const auto method = req.method();
    const bool read_only = method == http::verb::get || method == http::verb::head;

    if (target == "/" || target == "/index.html" || target == "/api/state" ||
        target == "/api/events") {
      if (!read_only) {
        auto res = plain(http::status::method_not_allowed, "read-only\n", version);
        res.set(http::field::allow, "GET, HEAD");
        return respond(std::move(res));
      }
      if (target == "/api/events") {
        if (method == http::verb::head) return respond(plain(http::status::ok, "", version));
        return start_stream();
      }
      Response res;
      if (target == "/api/state") {
        res = plain(http::status::ok, *server_->latest() + "\n", version, true);
      } else {
        res = plain(http::status::ok, server_->page, version);
        res.set(http::field::content_type, "text/html; charset=utf-8");
        res.set("Content-Security-Policy", kContentSecurityPolicy);
        res.set("Referrer-Policy", "no-referrer");
      }
      if (method == http::verb::head) {
        res.body().clear();
        res.prepare_payload();
      }
      return respond(std::move(res));
    }

    if (target.rfind("/api/", 0) == 0) {
      const std::string name(target.substr(5));
      Command command;
      {
        std::lock_guard lock(server_->mutex);
        if (const auto it = server_->commands.find(name); it != server_->commands.end())
          command = it->second;
      }
      if (!command) return respond(plain(http::status::not_found, "no such endpoint\n", version));
      if (method != http::verb::post) {
        auto res = plain(http::status::method_not_allowed, "use POST\n", version);
        res.set(http::field::allow, "POST");
        return respond(std::move(res));
      }
      if (server_->options.token.empty()) {
        server_->count(&DashboardCounters::refused);
        return respond(reply_json(http::status::forbidden,
                                  {{"error",
                                    "this dashboard is read-only: it was started "
                                    "without --http-token or TERMES_HTTP_TOKEN"}},
                                  version));
      }
      const std::string_view auth(req[http::field::authorization].data(),
                                  req[http::field::authorization].size());
      const bool bearer =
          auth.size() > 7 && beast::iequals(beast::string_view(auth.data(), 7), "Bearer ");
      if (!bearer || !same_secret(auth.substr(7), server_->options.token)) {
        server_->count(&DashboardCounters::refused);
        auto res = reply_json(
            http::status::unauthorized,
            {{"error", bearer ? "wrong token" : "needs Authorization: Bearer TOKEN"}}, version);
        res.set(http::field::www_authenticate, "Bearer realm=\"termes\"");
        return respond(std::move(res));
      }
      json body;
      if (!req.body().empty()) {
        body = json::parse(req.body(), nullptr, false);
        if (body.is_discarded()) {
          server_->log_bad(fmt::format("{}: POST {} with a body that is not JSON (400)", peer_,
                                       std::string(target)));
          return respond(
              reply_json(http::status::bad_request, {{"error", "the body is not JSON"}}, version));
        }
      }
      try {
        json out = command(body);
        server_->count(&DashboardCounters::commands);
        return respond(reply_json(http::status::ok, out, version));
      } catch (const CommandRefused& e) {
        return respond(reply_json(http::status::conflict, {{"error", e.what()}}, version));
      } catch (const std::exception& e) {
        fmt::print(stderr, "termes dashboard: command {} failed: {}\n", name, e.what());
        return respond(
            reply_json(http::status::internal_server_error, {{"error", e.what()}}, version));
      }
    }
    return respond(plain(http::status::not_found, "no such page\n", version));
  }

  void start_stream() {
    server_->count(&DashboardCounters::requests);
    if (server_->live_streams() >= server_->options.max_streams) {
      return send(
          plain(http::status::service_unavailable,
                fmt::format("at most {} event streams at once\n", server_->options.max_streams),
                11),
          false);
    }
    stream_.expires_never();
    closed_ = true;  // the socket is the stream's now
    auto stream = std::make_shared<StreamSession>(std::move(stream_), server_);
    server_->streams.push_back(stream);
    stream->start();
  }

  void send(Response res, bool keep) {
    server_->count(&DashboardCounters::requests);
    res.keep_alive(keep);
    auto owned = std::make_shared<Response>(std::move(res));
    stream_.expires_after(server_->options.idle_timeout);
    http::async_write(stream_, *owned,
                      [self = shared_from_this(), owned, keep](error_code ec, size_t) {
                        if (ec || !keep) return self->close();
                        self->read();
                      });
  }

  beast::tcp_stream stream_;
  std::shared_ptr<ServerCore> server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::string peer_;
  bool closed_ = false;
};

void ServerCore::accept() {
  acceptor.async_accept([self = shared_from_this()](error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted || !self->acceptor.is_open()) return;
    if (!ec) {
      if (self->connections >= self->options.max_connections) {
        error_code ignored;
        socket.close(ignored);
      } else {
        auto session = std::make_shared<HttpSession>(std::move(socket), self);
        self->sessions.erase(
            std::remove_if(self->sessions.begin(), self->sessions.end(),
                           [](const std::weak_ptr<HttpSession>& w) { return w.expired(); }),
            self->sessions.end());
        self->sessions.push_back(session);
        session->read();
      }
    }
    self->accept();
  });
}

void ServerCore::notify_streams() {
  for (const auto& w : streams)
    if (const auto s = w.lock()) s->notify();
}

DashboardServer::DashboardServer(DashboardOptions options)
    : impl_(std::make_shared<ServerCore>(std::move(options))) {
  ServerCore& s = *impl_;
  error_code ec;
  const auto address = asio::ip::make_address(s.options.address.host, ec);
  if (ec) throw std::system_error(ec, "bad address " + s.options.address.host);
  s.loopback = address.is_loopback();
  const tcp::endpoint endpoint(address, s.options.address.port);
  s.acceptor.open(endpoint.protocol());
  s.acceptor.set_option(asio::socket_base::reuse_address(true));
  s.acceptor.bind(endpoint, ec);
  if (ec) throw std::system_error(ec, "cannot listen on " + s.options.address.to_string());
  s.acceptor.listen(asio::socket_base::max_listen_connections);
  s.port = s.acceptor.local_endpoint().port();
  s.accept();
  thread_ = std::thread([core = impl_] {
    ServerCore& c = *core;
    for (;;) {
      try {
        c.io.run();
        return;
      } catch (const std::exception& e) {
        // A handler must never end the server; say so and go on.
        fmt::print(stderr, "termes dashboard: internal error: {}\n", e.what());
      }
    }
  });
}

void ServerCore::shut_down() {
  error_code ignored;
  acceptor.close(ignored);
  for (const auto& w : sessions)
    if (const auto s = w.lock()) s->close();
  for (const auto& w : streams)
    if (const auto s = w.lock()) s->close();
}

DashboardServer::~DashboardServer() {
  // Closing every socket and timer lets each handler finish, so that the
  // sessions (which hold the core) go and run() returns by itself; if some
  // handler still lingers after a grace period, stop the loop outright.
  asio::post(impl_->io, [core = impl_] { core->shut_down(); });
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (!impl_->io.stopped() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  impl_->io.stop();
  if (thread_.joinable()) thread_.join();
}

uint16_t DashboardServer::port() const { return impl_->port; }

std::string DashboardServer::url() const {
  HttpAddress a = impl_->options.address;
  a.port = port();
  return "http://" + a.to_string() + "/";
}

void DashboardServer::publish(json state) {
  std::string text = state.dump(-1, ' ', false, json::error_handler_t::replace);
  {
    std::lock_guard lock(impl_->mutex);
    impl_->state_text = std::move(text);
    ++impl_->version;
    impl_->document = std::make_shared<const std::string>(impl_->compose());
  }
  asio::post(impl_->io, [impl = impl_] { impl->notify_streams(); });
}

void DashboardServer::record(json event) {
  std::string text = event.dump(-1, ' ', false, json::error_handler_t::replace);
  std::lock_guard lock(impl_->mutex);
  impl_->events.push_back(std::move(text));
  while (impl_->events.size() > impl_->options.max_events) impl_->events.pop_front();
}

void DashboardServer::add_command(const std::string& name, Command handler) {
  std::lock_guard lock(impl_->mutex);
  impl_->commands[name] = std::move(handler);
}

bool DashboardServer::flush(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    auto done = std::make_shared<std::promise<bool>>();
    auto answer = done->get_future();
    asio::post(impl_->io, [impl = impl_, done] {
      bool all = true;
      for (const auto& w : impl->streams)
        if (const auto s = w.lock()) all = all && s->caught_up();
      done->set_value(all);
    });
    if (answer.wait_until(end) != std::future_status::ready) return false;
    if (answer.get()) return true;
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

DashboardCounters DashboardServer::counters() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->counters;
}

}  // namespace termes::dashboard

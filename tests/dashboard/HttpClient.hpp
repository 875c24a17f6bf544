#pragma once
// A deliberately small HTTP/1.1 client over a plain POSIX socket, for
// tests that must see exactly what goes over the wire: raw requests (also
// malformed ones), responses read to Content-Length or to the close, and an
// event stream read line by line with a deadline.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace termes::test {

/// One parsed response.
struct HttpResponse {
  int status = 0;
  std::map<std::string, std::string> headers;  ///< names lower-cased
  std::string body;

  std::string header(const std::string& name) const {
    const auto it = headers.find(name);
    return it == headers.end() ? "" : it->second;
  }
};

/// One TCP connection to 127.0.0.1:port.
class HttpConnection {
 public:
  explicit HttpConnection(uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) throw std::runtime_error("socket failed");
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error(std::string("connect failed: ") + std::strerror(errno));
  }
  ~HttpConnection() {
    if (fd_ >= 0) ::close(fd_);
  }
  HttpConnection(const HttpConnection&) = delete;
  HttpConnection& operator=(const HttpConnection&) = delete;

  /// Sends every byte of `data`; false if the peer closed first.
  bool send(const std::string& data) {
    for (size_t done = 0; done < data.size();) {
      const ssize_t n = ::send(fd_, data.data() + done, data.size() - done, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      done += static_cast<size_t>(n);
    }
    return true;
  }

  /// Reads one chunk, waiting until the deadline; false if nothing came
  /// (timeout or close).
  bool read_more(std::chrono::steady_clock::time_point end) {
    while (!closed_) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            end - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      const int ready = ::poll(&p, 1, static_cast<int>(left));
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) return false;
      char chunk[16384];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        closed_ = true;
        return false;
      }
      received_.append(chunk, static_cast<size_t>(n));
      return true;
    }
    return false;
  }

  /// Reads until `until` occurs in what was received (from `from` on), the
  /// peer closes, or the deadline passes. Returns everything received.
  const std::string& read_until(const std::string& until, std::chrono::milliseconds timeout,
                                size_t from = 0) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (received_.find(until, from) == std::string::npos && read_more(end)) {
    }
    return received_;
  }
  bool closed() const { return closed_; }
  const std::string& received() const { return received_; }

  /// Reads one whole response (headers, then Content-Length bytes, or to
  /// the close without one); nullopt if none came in time.
  std::optional<HttpResponse> response(
      std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
    read_until("\r\n\r\n", timeout);
    const size_t head_end = received_.find("\r\n\r\n");
    if (head_end == std::string::npos) return std::nullopt;
    HttpResponse r;
    const std::string head = received_.substr(0, head_end);
    size_t line_end = head.find("\r\n");
    const std::string status_line = head.substr(0, line_end);
    if (status_line.rfind("HTTP/1.", 0) != 0 || status_line.size() < 12) return std::nullopt;
    r.status = std::stoi(status_line.substr(9, 3));
    while (line_end != std::string::npos && line_end < head.size()) {
      const size_t start = line_end + 2;
      line_end = head.find("\r\n", start);
      const std::string line = head.substr(start, line_end - start);
      const size_t colon = line.find(':');
      if (colon == std::string::npos) continue;
      std::string name = line.substr(0, colon);
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      size_t v = colon + 1;
      while (v < line.size() && line[v] == ' ') ++v;
      r.headers[name] = line.substr(v);
    }
    const size_t body_start = head_end + 4;
    if (const auto length = r.header("content-length"); !length.empty()) {
      const size_t n = std::stoul(length);
      const auto end = std::chrono::steady_clock::now() + timeout;
      while (received_.size() < body_start + n && read_more(end)) {
      }
      if (received_.size() < body_start + n) return std::nullopt;
      r.body = received_.substr(body_start, n);
      received_.erase(0, body_start + n);
    } else {
      const auto end = std::chrono::steady_clock::now() + timeout;
      while (read_more(end)) {  // to the close
      }
      r.body = received_.substr(body_start);
      received_.clear();
    }
    return r;
  }

 private:
  int fd_ = -1;
  std::string received_;
  bool closed_ = false;
};

/// "METHOD TARGET HTTP/1.1" with a loopback Host, the extra header lines
/// (each ending in \r\n) and the body.
inline std::string http_request(const std::string& method, const std::string& target,
                                const std::string& extra_headers = "",
                                const std::string& body = "") {
  std::string r = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra_headers;
  if (!body.empty() || method == "POST")
    r += "Content-Length: " + std::to_string(body.size()) + "\r\n";
  return r + "\r\n" + body;
}

/// One request on a fresh connection.
inline std::optional<HttpResponse> http_exchange(uint16_t port, const std::string& request) {
  HttpConnection c(port);
  if (!c.send(request)) return std::nullopt;
  return c.response();
}

}  // namespace termes::test

// The dashboard server on its own, with no DDS: started on an ephemeral
// loopback port, fed snapshots, and spoken to over real sockets.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "HttpClient.hpp"
#include "termes/dashboard/Dashboard.hpp"

namespace termes::dashboard {
namespace {

using namespace std::chrono_literals;
using json = nlohmann::json;
using test::http_exchange;
using test::http_request;
using test::HttpConnection;

constexpr const char* kToken = "s3cret-token-for-tests";

json snapshot(int64_t tick, int32_t cell_height) {
  return {{"phase", "building"},
          {"rows", 1},
          {"cols", 2},
          {"tick", tick},
          {"heights", {cell_height, 0}},
          {"target", {2, 0}},
          {"operations_done", cell_height},
          {"operations_total", 2},
          {"robots",
           json::array({{{"id", 3}, {"cell", 1}, {"carrying", true}, {"state", "on the grid"}}})}};
}

/// A server with a "pause" command that counts its runs.
class DashboardServerTest : public ::testing::Test {
 protected:
  void start(std::string token, DashboardOptions extra = {}) {
    extra.address = {"127.0.0.1", 0};
    extra.token = std::move(token);
    extra.title = "test <build>";
    server_ = std::make_unique<DashboardServer>(extra);
    server_->add_command("pause", [this](const json& body) {
      ++paused_;
      last_body_ = body.dump();
      return json{{"paused", true}, {"text", "paused"}};
    });
    port_ = server_->port();
    ASSERT_NE(port_, 0);
  }
  std::optional<test::HttpResponse> get(const std::string& target) {
    return http_exchange(port_, http_request("GET", target));
  }
  json state() {
    const auto r = get("/api/state");
    EXPECT_TRUE(r);
    if (!r) return {};
    EXPECT_EQ(r->status, 200);
    return json::parse(r->body);
  }

  std::unique_ptr<DashboardServer> server_;
  uint16_t port_ = 0;
  std::atomic<int> paused_{0};
  std::string last_body_;
};

TEST_F(DashboardServerTest, ServesThePageWithTheSharedGridViewAndNoOutsideResources) {
  start(kToken);
  const auto r = get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->header("content-type"), "text/html; charset=utf-8");
  EXPECT_NE(r->header("content-security-policy").find("connect-src 'self'"), std::string::npos);
  EXPECT_EQ(r->body.rfind("<!doctype html>", 0), 0u);
  EXPECT_NE(r->body.find("function termesGridView("), std::string::npos);  // render's script
  EXPECT_NE(r->body.find("new EventSource(\"api/events\")"), std::string::npos);
  EXPECT_NE(r->body.find("test &lt;build&gt;"), std::string::npos);  // the title, escaped
  EXPECT_EQ(r->body.find("test <build>"), std::string::npos);
  EXPECT_EQ(r->body.find("@GRID_VIEW_JS@"), std::string::npos);
  EXPECT_EQ(r->body.find(" src="), std::string::npos);
}

TEST_F(DashboardServerTest, StateIsTheLatestSnapshotWithItsEvents) {
  start(kToken);
  json s = state();
  EXPECT_EQ(s["version"], 0);
  EXPECT_TRUE(s["state"].is_object());
  server_->record({{"kind", "lost"}, {"tick", 4}, {"text", "robot 3 lost"}});
  server_->publish(snapshot(7, 1));
  s = state();
  EXPECT_EQ(s["version"], 1);
  EXPECT_EQ(s["state"]["tick"], 7);
  EXPECT_EQ(s["state"]["heights"], json({1, 0}));
  ASSERT_EQ(s["events"].size(), 1u);
  EXPECT_EQ(s["events"][0]["text"], "robot 3 lost");
}

TEST_F(DashboardServerTest, OnlyTheNewestEventsAreKept) {
  start(kToken, {.max_events = 3});
  for (int i = 0; i < 5; ++i) server_->record({{"text", std::to_string(i)}});
  server_->publish(snapshot(1, 0));
  const json s = state();
  ASSERT_EQ(s["events"].size(), 3u);
  EXPECT_EQ(s["events"][0]["text"], "2");
  EXPECT_EQ(s["events"][2]["text"], "4");
}

TEST_F(DashboardServerTest, TheEventStreamDeliversAPushedUpdate) {
  start(kToken);
  server_->publish(snapshot(1, 0));
  HttpConnection c(port_);
  ASSERT_TRUE(c.send(http_request("GET", "/api/events")));
  // The current document comes at once...
  const std::string& got = c.read_until("\"tick\":1", 5s);
  ASSERT_NE(got.find("HTTP/1.1 200"), std::string::npos) << got;
  EXPECT_NE(got.find("Content-Type: text/event-stream"), std::string::npos) << got;
  ASSERT_NE(got.find("\"tick\":1"), std::string::npos) << got;
  // ...and a publish afterwards arrives on the same stream.
  const size_t seen = got.size();
  server_->publish(snapshot(2, 1));
  const std::string& more = c.read_until("\"tick\":2", 5s, seen);
  const size_t at = more.find("event: state\ndata: {\"version\":2", seen);
  ASSERT_NE(at, std::string::npos) << more.substr(seen);
  const size_t data = more.find("data: ", at) + 6;
  const size_t end = more.find("\n\n", data);
  ASSERT_NE(end, std::string::npos);
  const json doc = json::parse(more.substr(data, end - data));
  EXPECT_EQ(doc["state"]["tick"], 2);
  EXPECT_EQ(doc["state"]["heights"], json({1, 0}));
  EXPECT_TRUE(server_->flush(2s));
}

TEST_F(DashboardServerTest, StreamsAreBoundedInNumber) {
  start(kToken, {.max_streams = 2});
  std::vector<std::unique_ptr<HttpConnection>> open;
  for (int i = 0; i < 2; ++i) {
    open.push_back(std::make_unique<HttpConnection>(port_));
    ASSERT_TRUE(open.back()->send(http_request("GET", "/api/events")));
    ASSERT_NE(open.back()->read_until("event: state", 5s).find("event: state"), std::string::npos);
  }
  const auto third = http_exchange(port_, http_request("GET", "/api/events"));
  ASSERT_TRUE(third);
  EXPECT_EQ(third->status, 503);
  open.pop_back();  // one leaves: a place is free again
  bool admitted = false;
  for (int attempt = 0; attempt < 100 && !admitted; ++attempt) {
    HttpConnection c(port_);
    ASSERT_TRUE(c.send(http_request("GET", "/api/events")));
    admitted = c.read_until("event: state", 2s).find("event: state") != std::string::npos;
    if (!admitted) std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(admitted);
}

TEST_F(DashboardServerTest, APostWithoutTheTokenIsRefusedAndChangesNothing) {
  start(kToken);
  server_->publish(snapshot(1, 0));
  for (const std::string& auth : {std::string(), std::string("Authorization: Bearer wrong\r\n"),
                                  std::string("Authorization: Basic ") + kToken + "\r\n",
                                  std::string("Authorization: Bearer ") + kToken + "x\r\n"}) {
    const auto r = http_exchange(port_, http_request("POST", "/api/pause", auth));
    ASSERT_TRUE(r) << auth;
    EXPECT_EQ(r->status, 401) << auth;
    EXPECT_NE(r->header("www-authenticate").find("Bearer"), std::string::npos);
  }
  EXPECT_EQ(paused_, 0);
  EXPECT_EQ(server_->counters().refused, 4u);
  EXPECT_EQ(state()["version"], 1);  // nothing published, nothing changed
}

TEST_F(DashboardServerTest, WithTheTokenTheCommandRuns) {
  start(kToken);
  const auto r =
      http_exchange(port_, http_request("POST", "/api/pause",
                                        std::string("Authorization: Bearer ") + kToken + "\r\n",
                                        R"({"why":"test"})"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["paused"], true);
  EXPECT_EQ(paused_, 1);
  EXPECT_EQ(last_body_, R"({"why":"test"})");
  // The scheme is case-insensitive; the token is not.
  const auto lower = http_exchange(
      port_,
      http_request("POST", "/api/pause", std::string("Authorization: bearer ") + kToken + "\r\n"));
  ASSERT_TRUE(lower);
  EXPECT_EQ(lower->status, 200);
  EXPECT_EQ(paused_, 2);
  EXPECT_EQ(server_->counters().commands, 2u);
}

TEST_F(DashboardServerTest, WithNoTokenConfiguredEveryWriteIsRefused) {
  start("");
  for (const std::string& auth : {std::string(), std::string("Authorization: Bearer \r\n"),
                                  std::string("Authorization: Bearer anything\r\n")}) {
    const auto r = http_exchange(port_, http_request("POST", "/api/pause", auth));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 403) << auth;
  }
  EXPECT_EQ(paused_, 0);
}

TEST_F(DashboardServerTest, WrongMethodsAndUnknownPathsAreRefused) {
  start(kToken);
  const std::string auth = std::string("Authorization: Bearer ") + kToken + "\r\n";
  const auto get_pause = get("/api/pause");
  ASSERT_TRUE(get_pause);
  EXPECT_EQ(get_pause->status, 405);
  const auto post_state = http_exchange(port_, http_request("POST", "/api/state", auth));
  ASSERT_TRUE(post_state);
  EXPECT_EQ(post_state->status, 405);
  const auto unknown = http_exchange(port_, http_request("POST", "/api/explode", auth));
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  const auto nothing = get("/nothing-here");
  ASSERT_TRUE(nothing);
  EXPECT_EQ(nothing->status, 404);
  const auto not_json = http_exchange(port_, http_request("POST", "/api/pause", auth, "{oops"));
  ASSERT_TRUE(not_json);
  EXPECT_EQ(not_json->status, 400);
  EXPECT_EQ(paused_, 0);
}

TEST_F(DashboardServerTest, MalformedAndOversizedRequestsAreRefusedAndServingGoesOn) {
  start(kToken);
  server_->publish(snapshot(5, 1));
  const auto garbage = http_exchange(port_, "\x01\x02 not http at all\r\n\r\n");
  ASSERT_TRUE(garbage);
  EXPECT_EQ(garbage->status, 400);
  const auto bad_length = http_exchange(
      port_, "POST /api/pause HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: banana\r\n\r\n");
  ASSERT_TRUE(bad_length);
  EXPECT_EQ(bad_length->status, 400);
  // A body over 64 KB, refused on its Content-Length before it is read.
  const auto claimed = http_exchange(
      port_, "POST /api/pause HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 100000\r\n\r\n");
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->status, 413);
  // A body over 64 KB sent whole, with the right token: still refused.
  const auto big =
      http_exchange(port_, http_request("POST", "/api/pause",
                                        std::string("Authorization: Bearer ") + kToken + "\r\n",
                                        "[" + std::string(70 * 1024, ' ') + "]"));
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  // A header over 64 KB.
  const auto huge_header = http_exchange(
      port_,
      http_request("GET", "/api/state", "X-Padding: " + std::string(70 * 1024, 'x') + "\r\n"));
  ASSERT_TRUE(huge_header);
  EXPECT_EQ(huge_header->status, 413);
  EXPECT_EQ(paused_, 0);
  EXPECT_GE(server_->counters().bad_requests, 5u);
  // It is still serving, and still has the state.
  const json s = state();
  EXPECT_EQ(s["state"]["tick"], 5);
}

TEST_F(DashboardServerTest, RandomBytesNeverStopTheServer) {
  start(kToken);
  server_->publish(snapshot(3, 1));
  std::mt19937 random(6);
  for (int i = 0; i < 200; ++i) {
    std::string junk(1 + random() % 600, '\0');
    for (char& c : junk) c = static_cast<char>(random() % 256);
    if (i % 2) junk = "GET /" + junk;  // half of them look like a start
    HttpConnection c(port_);
    c.send(junk + "\r\n\r\n");
    c.response(200ms);  // whatever comes back, if anything
  }
  EXPECT_EQ(paused_, 0);
  EXPECT_EQ(state()["state"]["tick"], 3);
}

TEST_F(DashboardServerTest, AnIdleOrHalfSentRequestIsDroppedAfterTheTimeout) {
  start(kToken, {.idle_timeout = std::chrono::seconds(1)});
  HttpConnection c(port_);
  ASSERT_TRUE(c.send("GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\n"));  // never finished
  c.read_until("never comes", 4s);
  EXPECT_TRUE(c.closed()) << "a half-sent request held its connection for 4 s";
  EXPECT_TRUE(state().is_object());
}

TEST_F(DashboardServerTest, ConnectionsAreBoundedInNumber) {
  start(kToken, {.max_connections = 3});
  std::vector<std::unique_ptr<HttpConnection>> held;
  for (int i = 0; i < 3; ++i) {
    held.push_back(std::make_unique<HttpConnection>(port_));
    ASSERT_TRUE(held.back()->send(http_request("GET", "/api/state")));
    ASSERT_TRUE(held.back()->response()) << i;  // kept alive, still held
  }
  HttpConnection extra(port_);
  extra.send(http_request("GET", "/api/state"));
  extra.read_until("HTTP/1.1", 2s);
  EXPECT_TRUE(extra.closed());
  EXPECT_EQ(extra.received().find("200 OK"), std::string::npos);
  held.clear();
  bool served = false;
  for (int attempt = 0; attempt < 100 && !served; ++attempt) {
    const auto r = http_exchange(port_, http_request("GET", "/api/state"));
    served = r && r->status == 200;
    if (!served) std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(served);
}

TEST_F(DashboardServerTest, AForeignHostIsNotAnswered) {
  start(kToken);
  const auto r = http_exchange(port_, "GET /api/state HTTP/1.1\r\nHost: evil.example:80\r\n\r\n");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 421);
  const auto local = http_exchange(port_, "GET /api/state HTTP/1.1\r\nHost: localhost:1\r\n\r\n");
  ASSERT_TRUE(local);
  EXPECT_EQ(local->status, 200);
}

TEST_F(DashboardServerTest, KeepAliveConnectionsServeSeveralRequests) {
  start(kToken);
  server_->publish(snapshot(9, 2));
  HttpConnection c(port_);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(c.send(http_request("GET", "/api/state")));
    const auto r = c.response();
    ASSERT_TRUE(r) << i;
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(json::parse(r->body)["state"]["tick"], 9);
  }
}

TEST_F(DashboardServerTest, PublishingFromManyThreadsWhileClientsReadIsSafe) {
  start(kToken);
  // A state before the writers start: under load, the first read could
  // otherwise come before any writer's first publish, and find none.
  server_->publish(snapshot(0, 0));
  std::atomic<bool> stop{false};
  std::vector<std::thread> writers;
  for (int t = 0; t < 3; ++t)
    writers.emplace_back([&, t] {
      for (int i = 0; !stop; ++i) {
        server_->publish(snapshot(i, t));
        server_->record({{"text", std::to_string(i)}});
        // Three spinning writers on two cores can starve the server's
        // thread past the reads' timeouts; yielding keeps them concurrent.
        std::this_thread::yield();
      }
    });
  HttpConnection stream(port_);
  ASSERT_TRUE(stream.send(http_request("GET", "/api/events")));
  for (int i = 0; i < 30; ++i) {
    const json s = state();
    EXPECT_TRUE(s["state"].contains("tick"));
  }
  stream.read_until("event: state", 5s);
  stop = true;
  for (auto& w : writers) w.join();
  EXPECT_NE(stream.received().find("event: state"), std::string::npos);
}

TEST(HttpAddress, ParsesWhatTheOptionTakes) {
  EXPECT_EQ(parse_http_address("8080").host, "127.0.0.1");
  EXPECT_EQ(parse_http_address("8080").port, 8080);
  EXPECT_EQ(parse_http_address("127.0.0.1:0").port, 0);
  EXPECT_EQ(parse_http_address("localhost:9000").host, "127.0.0.1");
  EXPECT_EQ(parse_http_address("0.0.0.0:80").host, "0.0.0.0");
  EXPECT_EQ(parse_http_address("[::1]:8080").host, "::1");
  EXPECT_EQ(parse_http_address("[::1]:8080").to_string(), "[::1]:8080");
  for (const char* bad :
       {"", "http://127.0.0.1:8080", "127.0.0.1", "127.0.0.1:", "127.0.0.1:65536", "127.0.0.1:-1",
        "127.0.0.1:80x", "example.com:80", "::1:80", "[::1]80", "300.1.1.1:80", ":8080x"})
    EXPECT_THROW(parse_http_address(bad), std::invalid_argument) << bad;
}

TEST(HttpAddress, TheTokenComesFromTheOptionOrTheEnvironment) {
  ::setenv(kTokenVariable, "from-env", 1);
  EXPECT_EQ(token_from("given"), "given");
  EXPECT_EQ(token_from(""), "from-env");
  ::unsetenv(kTokenVariable);
  EXPECT_EQ(token_from(""), "");
}

TEST(DashboardServer, AnAddressInUseIsAClearError) {
  DashboardServer first({.address = {"127.0.0.1", 0}});
  try {
    DashboardServer second({.address = {"127.0.0.1", first.port()}});
    FAIL() << "bound a port in use";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace termes::dashboard

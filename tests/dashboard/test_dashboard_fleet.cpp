// The dashboard of a real DDS fleet: termes world, agents and a coordinator
// with --http as separate processes on the loopback profile (domain offsets
// 40 to 42). Its /api/state shows the build's progress live; a pause
// without the token changes nothing, with it the world stops advancing
// until resume; the page in headless Chromium shows the heights and robots
// of the paused state; the stream's last document is the finished target.
// A killed agent's robot shows as lost, and its work as reassigned to the
// robots left (offset 42).
// Bad --http values are exit status 2, and termes launch passes --http on.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "Chromium.hpp"
#include "HttpClient.hpp"
#include "dds/DdsTest.hpp"
#include "dds/FleetProcess.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/dashboard/Dashboard.hpp"
#include "termes/planner/Planner.hpp"

namespace termes::dashboard {
namespace {

using namespace std::chrono_literals;
using json = nlohmann::json;
using dds::test::NodeProcess;
namespace fs = std::filesystem;

const std::string kData = TERMES_DATA_DIR;
constexpr const char* kToken = "fleet-dashboard-token";

class FleetDashboard : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / fmt::format("termes-dashboard-fleet-{}", ::getpid());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    processes_.clear();
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::vector<std::string> common(uint32_t offset) const {
    return {"--domain",      std::to_string(dds::test::test_domain(offset)),
            "--profile",     "loopback",
            "--partition",   dds::test::test_partition(),
            "--max-seconds", "90"};
  }
  NodeProcess& start(const std::string& name, std::vector<std::string> args) {
    const std::string base = (dir_ / name).string();
    processes_.push_back(
        std::make_unique<NodeProcess>(TERMES_EXE, std::move(args), base + ".out", base + ".err"));
    EXPECT_TRUE(processes_.back()->started()) << name;
    return *processes_.back();
  }
  /// The port `process` said its dashboard listens on.
  static std::optional<uint16_t> dashboard_port(NodeProcess& process) {
    const std::regex said("dashboard at http://127\\.0\\.0\\.1:([0-9]+)/");
    std::optional<uint16_t> port;
    dds::test::eventually(
        [&] {
          std::smatch m;
          const std::string err = process.err();
          if (std::regex_search(err, m, said)) port = static_cast<uint16_t>(std::stoi(m[1]));
          return port.has_value() || !process.running();
        },
        20s);
    return port;
  }
  static std::optional<json> state(uint16_t port) {
    try {
      const auto r = test::http_exchange(port, test::http_request("GET", "/api/state"));
      if (!r || r->status != 200) return std::nullopt;
      return json::parse(r->body);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  static int post(uint16_t port, const std::string& what, const std::string& auth) {
    const auto r = test::http_exchange(port, test::http_request("POST", "/api/" + what, auth));
    return r ? r->status : 0;
  }

  fs::path dir_;
  std::vector<std::unique_ptr<NodeProcess>> processes_;
};

std::vector<int32_t> flat(const HeightMap& m) {
  return std::vector<int32_t>(m.data(), m.data() + m.size());
}

TEST_F(FleetDashboard, ServesLiveProgressPausesWithTheTokenAndEndsOnTheTarget) {
  const std::string input = kData + "/cube_3x3x3.txt";
  const Plan plan = planner::make_plan(read_structure(input));
  const auto args = common(40);
  const auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), args.begin(), args.end());
    return a;
  };
  NodeProcess& world = start("world", with({"world", input}));
  start("agent0", with({"agent", "--id", "0", "--count", "1", "--time-scale", "0.006"}));
  start("agent1", with({"agent", "--id", "1", "--count", "1", "--time-scale", "0.006"}));
  // The token by the environment, as termes launch hands it on.
  ::setenv(kTokenVariable, kToken, 1);
  NodeProcess& coordinator =
      start("coordinator", with({"coordinator", input, "--http", "127.0.0.1:0"}));
  ::unsetenv(kTokenVariable);
  const auto port = dashboard_port(coordinator);
  ASSERT_TRUE(port) << coordinator.err();

  // Follow the event stream all along: it must end with the finished build.
  test::HttpConnection stream(*port);
  ASSERT_TRUE(stream.send(test::http_request("GET", "/api/events")));

  // Live progress: operations done rise while the build runs.
  std::optional<json> first;
  ASSERT_TRUE(dds::test::eventually(
      [&] {
        first = state(*port);
        return first && first->at("state").value("operations_done", 0) > 0;
      },
      40s))
      << coordinator.err();
  const json& s0 = first->at("state");
  EXPECT_EQ(s0["rows"], plan.target().rows());
  EXPECT_EQ(s0["cols"], plan.target().cols());
  EXPECT_EQ(s0["target"], flat(plan.target()));
  EXPECT_EQ(s0["operations_total"], plan.operations());
  EXPECT_EQ(s0["heights"].size(), static_cast<size_t>(plan.target().size()));
  ASSERT_EQ(s0["robots"].size(), 2u);
  EXPECT_EQ(s0["robots"][0]["id"], 0);
  EXPECT_EQ(s0["robots"][1]["id"], 1);

  // Pausing without the token is refused and the build goes on.
  EXPECT_EQ(post(*port, "pause", ""), 401);
  EXPECT_EQ(post(*port, "pause", "Authorization: Bearer nope\r\n"), 401);
  const int64_t before = s0["operations_done"];
  ASSERT_TRUE(dds::test::eventually(
      [&] {
        const auto s = state(*port);
        return s && s->at("state")["operations_done"].get<int64_t>() > before;
      },
      30s))
      << "the build stopped without a pause";
  ASSERT_EQ(state(*port)->at("state")["paused"], false);

  // With the token it pauses: once the tick in flight has settled, the
  // world's tick and the operations stand still. On a loaded machine that
  // tick can take more than a second to settle, so wait until two looks
  // half a second apart agree before judging.
  const std::string auth = std::string("Authorization: Bearer ") + kToken + "\r\n";
  ASSERT_EQ(post(*port, "pause", auth), 200);
  std::optional<json> paused;
  ASSERT_TRUE(dds::test::eventually(
      [&] {
        const auto a = state(*port);
        std::this_thread::sleep_for(500ms);
        paused = state(*port);
        return a && paused && a->at("state")["tick"] == paused->at("state")["tick"] &&
               a->at("state")["operations_done"] == paused->at("state")["operations_done"];
      },
      20s))
      << "the world did not stand still after the pause";
  const json& p = paused->at("state");
  EXPECT_EQ(p["phase"], "paused");
  EXPECT_EQ(p["paused"], true);
  ASSERT_LT(p["operations_done"].get<int64_t>(), plan.operations()) << "built before the pause";
  std::this_thread::sleep_for(1500ms);
  const auto still = state(*port);
  ASSERT_TRUE(still);
  EXPECT_EQ(still->at("state")["tick"], p["tick"]);
  EXPECT_EQ(still->at("state")["operations_done"], p["operations_done"]);
  EXPECT_EQ(still->at("state")["heights"], p["heights"]);
  EXPECT_TRUE(coordinator.running());

  // The page, in a real browser, shows what the state says (it holds still).
  if (const auto binary = test::Chromium::find()) {
    test::Chromium browser(*binary, "MAP * ~NOTFOUND, EXCLUDE 127.0.0.1");
    const std::string session = browser.open(fmt::format("http://127.0.0.1:{}/", *port));
    browser.evaluate(session,
                     "new Promise((done, fail) => { const t0 = Date.now(); (function poll() {"
                     " if (+document.body.dataset.version > 0) return done(true);"
                     " if (Date.now() - t0 > 15000) return fail('no update');"
                     " setTimeout(poll, 20); })(); })");
    const json shown = browser.evaluate(session, R"JS((() => ({
      phase: document.getElementById('phase').textContent,
      ops: +document.getElementById('ops').textContent,
      cells: [...document.querySelectorAll('#view rect.cell')].map((r) =>
        [+r.dataset.r, +r.dataset.c, +r.getAttribute('data-h')]),
      robots: [...document.querySelectorAll('#view g.robot')].map((g) =>
        [+g.dataset.robot, +g.dataset.cell, g.getAttribute('display') !== 'none']),
    }))())JS");
    const json& now = still->at("state");
    EXPECT_EQ(shown["phase"], "paused");
    EXPECT_EQ(shown["ops"], now["operations_done"]);
    const auto cols = now["cols"].get<int>();
    ASSERT_EQ(shown["cells"].size(), now["heights"].size());
    for (const auto& c : shown["cells"])
      EXPECT_EQ(c[2], now["heights"][c[0].get<size_t>() * cols + c[1].get<size_t>()])
          << "cell (" << c[0] << ", " << c[1] << ")";
    ASSERT_EQ(shown["robots"].size(), now["robots"].size());
    for (size_t k = 0; k < now["robots"].size(); ++k) {
      EXPECT_EQ(shown["robots"][k][0], now["robots"][k]["id"]);
      EXPECT_EQ(shown["robots"][k][1], now["robots"][k]["cell"]);
      EXPECT_EQ(shown["robots"][k][2], now["robots"][k]["cell"].get<int>() >= 0);
    }
  } else {
    std::printf("chromium not installed: the page was not checked in a browser\n");
  }

  // Resume: the build finishes, and the stream's last word is the target.
  EXPECT_EQ(post(*port, "resume", ""), 401);
  ASSERT_EQ(post(*port, "resume", auth), 200);
  ASSERT_EQ(coordinator.wait_for(60s), 0) << coordinator.err();
  stream.read_until("\"finished\":true", 5s);
  const std::string& got = stream.received();
  const size_t at = got.rfind("data: ");
  ASSERT_NE(at, std::string::npos);
  const json last = json::parse(got.substr(at + 6, got.find("\n\n", at) - at - 6));
  const json& end = last["state"];
  EXPECT_EQ(end["phase"], "finished");
  EXPECT_EQ(end["operations_done"], plan.operations());
  EXPECT_EQ(end["heights"], flat(plan.target()));
  std::vector<std::string> texts;
  for (const auto& e : last["events"]) texts.push_back(e["text"]);
  EXPECT_NE(std::find(texts.begin(), texts.end(),
                      "paused from the dashboard: no new ticks are issued; robots wait"),
            texts.end());
  EXPECT_NE(std::find(texts.begin(), texts.end(), "resumed from the dashboard"), texts.end());
  int64_t done_by_robots = 0;
  for (const auto& r : end["robots"]) {
    done_by_robots += r["operations"].get<int64_t>();
    EXPECT_GT(r["tasks"].get<int64_t>(), 0) << "robot " << r["id"] << " did no task";
  }
  EXPECT_EQ(done_by_robots, plan.operations());
  world.signal(SIGTERM);
}

TEST_F(FleetDashboard, ALostRobotShowsAsLostAndItsWorkAsReassigned) {
  const std::string input = kData + "/cube_3x3x3.txt";
  const auto args = common(42);
  const auto with = [&](std::vector<std::string> a) {
    a.insert(a.end(), args.begin(), args.end());
    return a;
  };
  NodeProcess& world = start("world", with({"world", input}));
  std::vector<NodeProcess*> agents;
  for (int k = 0; k < 3; ++k)
    agents.push_back(&start(
        fmt::format("agent{}", k),
        with({"agent", "--id", std::to_string(k), "--count", "1", "--time-scale", "0.006"})));
  NodeProcess& coordinator =
      start("coordinator", with({"coordinator", input, "--http", "127.0.0.1:0"}));
  const auto port = dashboard_port(coordinator);
  ASSERT_TRUE(port) << coordinator.err();
  ASSERT_TRUE(dds::test::eventually(
      [&] {
        const auto s = state(*port);
        return s && s->at("state").value("operations_done", 0) >= 3;
      },
      40s))
      << coordinator.err();
  agents[1]->signal(SIGKILL);
  std::optional<json> doc;
  const auto has = [&](const std::string& kind) {
    for (const auto& e : doc->at("events"))
      if (e.value("kind", "") == kind && e.value("robot", -1) == 1) return true;
    return false;
  };
  ASSERT_TRUE(dds::test::eventually(
      [&] {
        doc = state(*port);
        return doc && has("lost") && has("reassigned");
      },
      20s))
      << coordinator.err();
  for (const auto& e : doc->at("events"))
    if (e.value("kind", "") == "reassigned") {
      EXPECT_EQ(e["to"], json({0, 2}));
      EXPECT_NE(e["text"].get<std::string>().find("resumed with robots 0, 2"), std::string::npos)
          << e["text"];
    }
  const json& s = doc->at("state");
  EXPECT_GE(s["reassignments"].get<int64_t>(), 1);
  EXPECT_GE(s["resumptions"].get<int64_t>(), 1);
  bool listed = false;
  for (const auto& r : s["robots"])
    if (r["id"] == 1) {
      listed = true;
      EXPECT_EQ(r["state"], "lost");
    }
  EXPECT_TRUE(listed);
  // The others finish the build, and the last state says so.
  ASSERT_EQ(coordinator.wait_for(60s), 0) << coordinator.err();
  world.signal(SIGTERM);
  EXPECT_EQ(world.wait_for(20s), 0);
  EXPECT_NE(world.out().find("target=reached"), std::string::npos) << world.out();
}

TEST_F(FleetDashboard, ABadHttpAddressIsExitStatusTwo) {
  const std::string input = kData + "/cube_3x3x3.txt";
  for (const std::string bad : {"nonsense", "127.0.0.1:70000", "example.com:80", "http://x:1"}) {
    for (const std::string command : {"coordinator", "launch"}) {
      NodeProcess& p = start("bad-" + command, {command, input, "--http", bad});
      EXPECT_EQ(p.wait_for(20s), 2) << command << " --http " << bad << ": " << p.err();
      EXPECT_NE(p.err().find("--http"), std::string::npos) << p.err();
    }
  }
}

TEST_F(FleetDashboard, LaunchPassesTheDashboardToItsCoordinator) {
  const std::string input = kData + "/column_2x2x3.txt";
  auto args = common(41);
  std::vector<std::string> launch = {"launch",       input, "-k",     "2",
                                     "--time-scale", "0",   "--http", "127.0.0.1:0",
                                     "--http-token", kToken};
  launch.insert(launch.end(), args.begin(), args.end());
  NodeProcess& p = start("launch", launch);
  const auto port = dashboard_port(p);
  ASSERT_TRUE(port) << p.err();
  EXPECT_NE(p.err().find("pause and resume with the token"), std::string::npos) << p.err();
  ASSERT_EQ(p.wait_for(60s), 0) << p.err();
  EXPECT_NE(p.out().find("coordinator: "), std::string::npos) << p.out();
}

}  // namespace
}  // namespace termes::dashboard

// The replay page in a real headless Chromium, opened from a file:// URL
// with no network: it loads, shows tick 0 and the makespan, and what it
// shows after the slider moves or play runs matches the schedule at that
// tick (counters, every cell's height, every robot's cell and load).
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "Chromium.hpp"
#include "Expect.hpp"
#include "TempDir.hpp"
#include "termes/core/ScheduleFile.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/planner/Planner.hpp"
#include "termes/render/Render.hpp"
#include "termes/sim/Simulator.hpp"

namespace termes::render {
namespace {

using json = nlohmann::json;

// What the page shows, read from its DOM and layout.
constexpr const char* kReadPage = R"JS((() => {
  const text = (id) => document.getElementById(id).textContent;
  const view = document.getElementById('view');
  const cells = [...view.querySelectorAll('rect.cell')].map((r) => {
    const b = r.getBoundingClientRect();
    return {r: +r.dataset.r, c: +r.dataset.c, h: +r.getAttribute('data-h'),
            x0: b.left, y0: b.top, x1: b.right, y1: b.bottom};
  });
  const labels = [...view.querySelectorAll('text.height-label')].map((t) => t.textContent);
  const robots = [...view.querySelectorAll('g.robot')].map((g) => {
    const b = g.querySelector('circle').getBoundingClientRect();
    const load = g.querySelector('.carried').getBoundingClientRect();
    return {id: +g.dataset.robot, shown: b.width > 0, x: (b.left + b.right) / 2,
            y: (b.top + b.bottom) / 2, carrying: load.width > 0};
  });
  return {ready: document.body.dataset.ready === '1', tick: +text('tick'), ops: +text('ops'),
          opsTotal: +text('ops-total'), makespan: +text('makespan'), onGrid: +text('on-grid'),
          slider: +document.getElementById('slider').value,
          sliderMax: +document.getElementById('slider').max,
          play: text('play'), cells, labels, robots};
})())JS";

class ReplayInChromium : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto binary = test::Chromium::find();
    if (!binary) return;
    browser_ = std::make_unique<test::Chromium>(*binary);
    dir_ = std::make_unique<test::TempDir>();
  }
  static void TearDownTestSuite() {
    browser_.reset();
    dir_.reset();
  }
  void SetUp() override {
    if (!browser_)
      GTEST_SKIP() << "chromium is not installed (Debian: apt-get install chromium); "
                      "set TERMES_CHROMIUM to use another binary";
  }

  // Writes the page for `s` and opens it; checks the load was offline.
  std::string open(const Schedule& s, const std::string& name, const std::string& fragment = "") {
    const std::string path = dir_->file(name + ".html");
    test::spit(path, replay_html(s, name));
    const size_t before = browser_->events().size();
    const std::string session = browser_->open("file://" + path + fragment);
    // Let any late request or error surface before judging.
    browser_->evaluate(session, "new Promise((done) => setTimeout(done, 100))");
    const auto& events = browser_->events();
    for (size_t i = before; i < events.size(); ++i) {
      const json& e = events[i];
      if (e.value("sessionId", "") != session) continue;
      const std::string method = e.value("method", "");
      if (method == "Network.requestWillBeSent") {
        const std::string url = e["params"]["request"]["url"];
        EXPECT_EQ(url.rfind("file://", 0), 0u) << "the page fetched " << url;
      }
      EXPECT_NE(method, "Runtime.exceptionThrown") << e.dump();
      if (method == "Runtime.consoleAPICalled") {
        EXPECT_NE(e["params"].value("type", ""), "error") << e.dump();
      }
      if (method == "Log.entryAdded") {
        EXPECT_NE(e["params"]["entry"].value("level", ""), "error") << e.dump();
      }
    }
    return session;
  }

  json read(const std::string& session) { return browser_->evaluate(session, kReadPage); }

  void set_slider(const std::string& session, int64_t tick) {
    browser_->evaluate(session, "(() => { const s = document.getElementById('slider'); s.value = " +
                                    std::to_string(tick) +
                                    "; s.dispatchEvent(new Event('input', {bubbles: true})); })()");
  }
  void click(const std::string& session, const std::string& id) {
    browser_->evaluate(session, "document.getElementById('" + id + "').click()");
  }

  // Everything the page shows agrees with the schedule at the tick it shows.
  static void expect_matches(const Schedule& s, const json& page) {
    const int64_t tick = page["tick"];
    SCOPED_TRACE("tick " + std::to_string(tick));
    const test::ScheduleState want = test::schedule_state(s, tick);
    EXPECT_TRUE(page["ready"].get<bool>());
    EXPECT_EQ(page["makespan"], s.makespan);
    EXPECT_EQ(page["sliderMax"], s.makespan);
    EXPECT_EQ(page["slider"], tick);
    EXPECT_EQ(page["ops"], want.operations);
    EXPECT_EQ(page["opsTotal"], s.operations());
    const Grid& g = s.workspace;
    const json& cells = page["cells"];
    ASSERT_EQ(static_cast<int64_t>(cells.size()), int64_t{g.cells()});
    const json& labels = page["labels"];
    for (size_t i = 0; i < cells.size(); ++i) {
      const int32_t cell = g.index(cells[i]["r"], cells[i]["c"]);
      const int32_t h = want.heights.data()[cell];
      EXPECT_EQ(cells[i]["h"], h) << "cell " << cell;
      if (!labels.empty()) {
        EXPECT_EQ(labels[i], h > 0 ? std::to_string(h) : "") << "cell " << cell;
      }
    }
    const json& robots = page["robots"];
    ASSERT_EQ(static_cast<int32_t>(robots.size()), s.robots);
    int on_grid = 0;
    for (const json& robot : robots) {
      const auto k = static_cast<size_t>(robot["id"].get<int>());
      const int32_t where = want.cell[k];
      EXPECT_EQ(robot["shown"].get<bool>(), where >= 0) << "robot " << k;
      if (where < 0) continue;
      ++on_grid;
      EXPECT_EQ(robot["carrying"].get<bool>(), want.carrying[k]) << "robot " << k;
      // Its circle's centre lies in the cell the schedule has it on.
      const json* box = nullptr;
      for (const json& c : cells)
        if (g.index(c["r"], c["c"]) == where) box = &c;
      ASSERT_NE(box, nullptr);
      const double x = robot["x"], y = robot["y"];
      EXPECT_TRUE(x > (*box)["x0"].get<double>() && x < (*box)["x1"].get<double>() &&
                  y > (*box)["y0"].get<double>() && y < (*box)["y1"].get<double>())
          << "robot " << k << " is not drawn on cell " << where;
    }
    EXPECT_EQ(page["onGrid"], on_grid);
  }

  // Presses play and waits until the tick shown reaches `at_least`.
  json play_until(const std::string& session, int64_t at_least) {
    click(session, "play");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    for (;;) {
      const int64_t tick =
          browser_->evaluate(session, "+document.getElementById('tick').textContent");
      if (tick >= at_least) break;
      if (std::chrono::steady_clock::now() > deadline) {
        ADD_FAILURE() << "play did not reach tick " << at_least << " (at " << tick << ")";
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
    }
    return read(session);
  }

  static Schedule simulated() {
    const Plan plan = planner::make_plan(read_structure(TERMES_DATA_DIR "/cube_3x3x3.txt"));
    sim::SimOptions options;
    options.robots = 3;
    return sim::simulate(plan, options).schedule;
  }

  static std::unique_ptr<test::Chromium> browser_;
  static std::unique_ptr<test::TempDir> dir_;
};

std::unique_ptr<test::Chromium> ReplayInChromium::browser_;
std::unique_ptr<test::TempDir> ReplayInChromium::dir_;

TEST_F(ReplayInChromium, LoadsOfflineAndShowsTickZeroAndTheMakespan) {
  const Schedule s = read_schedule(TERMES_DATA_DIR "/schedules/staircase.json");
  const std::string session = open(s, "staircase");
  const json page = read(session);
  EXPECT_EQ(page["tick"], 0);
  EXPECT_EQ(page["ops"], 0);
  EXPECT_EQ(page["makespan"], 14);
  EXPECT_EQ(page["onGrid"], 0);
  EXPECT_EQ(page["play"], "Play");
  expect_matches(s, page);
  // A #tick=N fragment opens the page at tick N.
  const json at5 = read(open(s, "staircase-at-5", "#tick=5"));
  EXPECT_EQ(at5["tick"], 5);
  expect_matches(s, at5);
}

TEST_F(ReplayInChromium, TheSliderShowsEveryTickForwardsAndBackwards) {
  for (const char* name : {"staircase", "reconfigure"}) {
    const Schedule s = read_schedule(std::string(TERMES_DATA_DIR "/schedules/") + name + ".json");
    const std::string session = open(s, name);
    for (int64_t t = 0; t <= s.makespan; ++t) {
      set_slider(session, t);
      const json page = read(session);
      EXPECT_EQ(page["tick"], t);
      expect_matches(s, page);
    }
    for (int64_t t = s.makespan; t >= 0; t -= 3) {
      set_slider(session, t);
      expect_matches(s, read(session));
    }
  }
}

TEST_F(ReplayInChromium, PlayAdvancesTheTickAndTheOperationsFollowTheSchedule) {
  const Schedule s = simulated();
  ASSERT_GT(s.makespan, 20);
  const std::string session = open(s, "cube3");
  expect_matches(s, read(session));
  // Play at 25 ticks a second until past tick 5, then pause.
  browser_->evaluate(session,
                     "(() => { const sp = document.getElementById('speed'); sp.value = '25'; "
                     "sp.dispatchEvent(new Event('change')); })()");
  json page = play_until(session, 5);
  click(session, "play");
  page = read(session);
  EXPECT_EQ(page["play"], "Play");
  EXPECT_GE(page["tick"].get<int64_t>(), 5);
  expect_matches(s, page);
  // Paused means paused.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(read(session)["tick"], page["tick"]);
  // Scattered ticks, jumping back and forth past the checkpoints.
  for (int64_t t :
       {s.makespan, s.makespan / 2, int64_t{1}, s.makespan - 1, s.makespan / 3, int64_t{0}}) {
    set_slider(session, t);
    page = read(session);
    EXPECT_EQ(page["tick"], t);
    expect_matches(s, page);
  }
  // Played fast to the end, it stops there with the whole schedule done.
  browser_->evaluate(session,
                     "(() => { const sp = document.getElementById('speed'); sp.value = '500'; "
                     "sp.dispatchEvent(new Event('change')); })()");
  page = play_until(session, s.makespan);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  page = read(session);
  EXPECT_EQ(page["tick"], s.makespan);
  EXPECT_EQ(page["ops"], s.operations());
  EXPECT_EQ(page["play"], "Play");
  expect_matches(s, page);
  // The step buttons move one tick.
  click(session, "prev");
  EXPECT_EQ(read(session)["tick"], s.makespan - 1);
  click(session, "next");
  EXPECT_EQ(read(session)["tick"], s.makespan);
}

}  // namespace
}  // namespace termes::render

// The live dashboard page in a real headless Chromium (the replay tests'
// browser driver, tests/render/Chromium.hpp): a dashboard server in this
// process is fed snapshots that change over time, and the page must show
// each one once its update has arrived over the event stream: every cell's
// height, every robot's cell and load, the counters and the events. Its
// pause button must be refused without the token and work with it.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "Chromium.hpp"
#include "termes/dashboard/Dashboard.hpp"

namespace termes::dashboard {
namespace {

using json = nlohmann::json;

constexpr const char* kToken = "browser-test-token";
constexpr int kRows = 3, kCols = 4;

// What the page shows, from its DOM and layout.
constexpr const char* kReadPage = R"JS((() => {
  const view = document.getElementById('view');
  const text = (id) => document.getElementById(id).textContent;
  const cells = [...view.querySelectorAll('rect.cell')].map((r) => ({
    r: +r.dataset.r, c: +r.dataset.c, h: +r.getAttribute('data-h')}));
  const robots = [...view.querySelectorAll('g.robot')].map((g) => {
    const b = g.querySelector('circle').getBoundingClientRect();
    const load = g.querySelector('.carried').getBoundingClientRect();
    return {id: +g.dataset.robot, cell: +g.dataset.cell, shown: b.width > 0,
            x: (b.left + b.right) / 2, y: (b.top + b.bottom) / 2, carrying: load.width > 0};
  });
  const cellBox = (r, c) => {
    const e = view.querySelector(`rect.cell[data-r="${r}"][data-c="${c}"]`).getBoundingClientRect();
    return {x0: e.left, y0: e.top, x1: e.right, y1: e.bottom};
  };
  const rows = [...document.querySelectorAll('#robot-rows tr')].map((tr) => ({
    id: +tr.dataset.robot, cell: +tr.dataset.cell, state: tr.dataset.state,
    cells: [...tr.children].map((td) => td.textContent.trim())}));
  return {version: +document.body.dataset.version, tick: +text('tick'), ops: +text('ops'),
          opsTotal: +text('ops-total'), phase: text('phase'), link: text('link'),
          cells, robots, rows, boxes: robots.map((g) => g.cell >= 0 ? cellBox(Math.floor(g.cell / 4), g.cell % 4) : null),
          events: [...document.querySelectorAll('#events li')].map((li) => li.textContent),
          control: text('control-status')};
})())JS";

struct Robot {
  int32_t id, cell;
  bool carrying;
};

json snapshot(int64_t tick, const std::vector<int32_t>& heights, const std::vector<Robot>& robots,
              int64_t done) {
  json rs = json::array();
  for (const Robot& r : robots)
    rs.push_back({{"id", r.id},
                  {"cell", r.cell},
                  {"carrying", r.carrying},
                  {"state", r.cell >= 0 ? "on the grid" : "in the reservoir"},
                  {"operations", r.id + 1},
                  {"tasks", r.id},
                  {"task", 7},
                  {"doing", "move"}});
  return {{"phase", "building"},
          {"rows", kRows},
          {"cols", kCols},
          {"tick", tick},
          {"heights", heights},
          {"target", std::vector<int32_t>{2, 2, 1, 0, 3, 3, 1, 0, 1, 1, 1, 0}},
          {"operations_done", done},
          {"operations_total", 40},
          {"robots_active", robots.size()},
          {"robots", rs}};
}

class DashboardInChromium : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (const auto binary = test::Chromium::find())
      browser_ = std::make_unique<test::Chromium>(*binary, "MAP * ~NOTFOUND, EXCLUDE 127.0.0.1");
  }
  static void TearDownTestSuite() { browser_.reset(); }
  void SetUp() override {
    if (!browser_)
      GTEST_SKIP() << "chromium is not installed (Debian: apt-get install chromium); "
                      "set TERMES_CHROMIUM to use another binary";
    server_ = std::make_unique<DashboardServer>(
        DashboardOptions{.address = {"127.0.0.1", 0}, .token = kToken, .title = "browser test"});
    server_->add_command("pause", [this](const json&) {
      ++pauses_;
      return json{{"paused", true}, {"text", "paused"}};
    });
  }

  // Waits in the page until it shows document version `v`, then reads it.
  json shown_at(const std::string& session, int v) {
    browser_->evaluate(session,
                       "new Promise((done, fail) => { const t0 = Date.now(); "
                       "(function poll() { if (+document.body.dataset.version >= " +
                           std::to_string(v) +
                           ") return done(true); if (Date.now() - t0 > 15000) "
                           "return fail('no update'); setTimeout(poll, 20); })(); })");
    return browser_->evaluate(session, kReadPage);
  }

  // The page shows exactly `heights` and `robots`.
  void expect_shows(const json& page, const std::vector<int32_t>& heights,
                    const std::vector<Robot>& robots) {
    ASSERT_EQ(page["cells"].size(), heights.size());
    for (const auto& c : page["cells"]) {
      const int i = c["r"].get<int>() * kCols + c["c"].get<int>();
      EXPECT_EQ(c["h"].get<int>(), heights[static_cast<size_t>(i)])
          << "cell (" << c["r"] << ", " << c["c"] << ")";
    }
    ASSERT_EQ(page["robots"].size(), robots.size());
    ASSERT_EQ(page["rows"].size(), robots.size());
    for (size_t k = 0; k < robots.size(); ++k) {
      const json& g = page["robots"][k];
      const Robot& want = robots[k];
      EXPECT_EQ(g["id"], want.id);
      EXPECT_EQ(g["cell"], want.cell) << "robot " << want.id;
      EXPECT_EQ(g["shown"], want.cell >= 0) << "robot " << want.id;
      if (want.cell >= 0) {
        EXPECT_EQ(g["carrying"], want.carrying) << "robot " << want.id;
        // Drawn inside its cell, not merely labelled with it.
        const json& box = page["boxes"][k];
        EXPECT_GT(g["x"].get<double>(), box["x0"].get<double>());
        EXPECT_LT(g["x"].get<double>(), box["x1"].get<double>());
        EXPECT_GT(g["y"].get<double>(), box["y0"].get<double>());
        EXPECT_LT(g["y"].get<double>(), box["y1"].get<double>());
      }
      const json& row = page["rows"][k];
      EXPECT_EQ(row["id"], want.id);
      EXPECT_EQ(row["cell"], want.cell);
      EXPECT_EQ(row["cells"][3], want.carrying ? "yes" : "") << "carrying column";
    }
  }

  static std::unique_ptr<test::Chromium> browser_;
  std::unique_ptr<DashboardServer> server_;
  std::atomic<int> pauses_{0};
};
std::unique_ptr<test::Chromium> DashboardInChromium::browser_;

TEST_F(DashboardInChromium, ShowsEachLiveUpdateAsItArrives) {
  const std::vector<int32_t> h1 = {1, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0};
  const std::vector<Robot> r1 = {{0, 5, true}, {2, -1, false}};
  server_->publish(snapshot(10, h1, r1, 3));  // version 1
  const std::string session = browser_->open(server_->url());
  json page = shown_at(session, 1);
  EXPECT_EQ(page["version"], 1);
  EXPECT_EQ(page["tick"], 10);
  EXPECT_EQ(page["ops"], 3);
  EXPECT_EQ(page["opsTotal"], 40);
  EXPECT_EQ(page["phase"], "building");
  EXPECT_EQ(page["link"], "live");
  expect_shows(page, h1, r1);

  // The build moves on: blocks change, robots move, one appears, one
  // event. The page must follow without being reloaded.
  const std::vector<int32_t> h2 = {2, 1, 0, 0, 1, 2, 1, 0, 0, 0, 3, 0};
  const std::vector<Robot> r2 = {{0, 6, false}, {2, 0, true}, {5, 11, false}};
  server_->record({{"kind", "lost"}, {"tick", 11}, {"text", "robot 1 lost (liveliness)"}});
  server_->publish(snapshot(11, h2, r2, 9));  // version 2
  page = shown_at(session, 2);
  EXPECT_EQ(page["version"], 2);
  EXPECT_EQ(page["tick"], 11);
  EXPECT_EQ(page["ops"], 9);
  expect_shows(page, h2, r2);
  ASSERT_EQ(page["events"].size(), 1u);
  EXPECT_EQ(page["events"][0], "tick 11: robot 1 lost (liveliness)");

  // A robot leaves the state: its glyph is hidden, its row gone.
  const std::vector<Robot> r3 = {{2, 1, false}};
  server_->publish(snapshot(12, h2, r3, 9));  // version 3
  page = shown_at(session, 3);
  EXPECT_EQ(page["rows"].size(), 1u);
  size_t visible = 0;
  for (const auto& g : page["robots"]) visible += g["shown"].get<bool>() ? 1 : 0;
  EXPECT_EQ(visible, 1u);
}

TEST_F(DashboardInChromium, ThePauseButtonNeedsTheToken) {
  server_->publish(snapshot(1, std::vector<int32_t>(kRows * kCols, 0), {}, 0));
  const std::string session = browser_->open(server_->url());
  shown_at(session, 1);
  const auto click_and_wait = [&] {
    browser_->evaluate(session,
                       "document.getElementById('control-status').textContent = '';"
                       "document.getElementById('pause').click();"
                       "new Promise((done) => { (function poll() {"
                       "  if (document.getElementById('control-status').textContent) done(true);"
                       "  else setTimeout(poll, 20); })(); })");
    return browser_->evaluate(session, "document.getElementById('control-status').textContent")
        .get<std::string>();
  };
  const std::string refused = click_and_wait();
  EXPECT_NE(refused.find("refused (401)"), std::string::npos) << refused;
  EXPECT_EQ(pauses_, 0);
  browser_->evaluate(session, "document.getElementById('token').value = 'wrong'");
  EXPECT_NE(click_and_wait().find("refused (401)"), std::string::npos);
  EXPECT_EQ(pauses_, 0);
  browser_->evaluate(session,
                     std::string("document.getElementById('token').value = '") + kToken + "'");
  const std::string accepted = click_and_wait();
  EXPECT_EQ(accepted, "pause: paused");
  EXPECT_EQ(pauses_, 1);
}

}  // namespace
}  // namespace termes::dashboard

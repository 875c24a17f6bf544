// The replay page as a file: self-contained, the schedule embedded intact,
// the stable ids there. (test_replay_browser.cpp runs it in Chromium.)
#include <gtest/gtest.h>

#include <regex>

#include "termes/core/InputError.hpp"
#include "termes/core/ScheduleFile.hpp"
#include "termes/render/Render.hpp"

namespace termes::render {
namespace {

Schedule staircase() { return read_schedule(TERMES_DATA_DIR "/schedules/staircase.json"); }

std::string embedded_json(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"schedule\">";
  const size_t a = page.find(open);
  EXPECT_NE(a, std::string::npos);
  const size_t b = page.find("</script>", a);
  return page.substr(a + open.size(), b - a - open.size());
}

TEST(ReplayHtml, LoadsNothingFromAnywhere) {
  const std::string page = replay_html(staircase(), "staircase.json");
  EXPECT_EQ(page.rfind("<!doctype html>", 0), 0u);
  // No external resources of any kind.
  for (const char* banned : {" src=", "<link", "@import", "url(", "fetch(", "XMLHttpRequest",
                             "WebSocket", "EventSource", "import(", "https:"})
    EXPECT_EQ(page.find(banned), std::string::npos) << banned;
  // The only http: is the SVG namespace name, which is never fetched.
  const std::regex http("http:[^\"]*");
  for (auto it = std::sregex_iterator(page.begin(), page.end(), http); it != std::sregex_iterator();
       ++it)
    EXPECT_EQ(it->str(), "http://www.w3.org/2000/svg");
  // And a policy that forbids fetching, should anything try.
  EXPECT_NE(page.find("Content-Security-Policy"), std::string::npos);
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos);
}

TEST(ReplayHtml, EmbedsTheScheduleAsItsOwnJson) {
  for (const char* name : {"staircase.json", "reconfigure.json"}) {
    const Schedule s = read_schedule(std::string(TERMES_DATA_DIR "/schedules/") + name);
    const Schedule back = parse_schedule(embedded_json(replay_html(s, name)), "embedded");
    EXPECT_EQ(back.workspace.rows, s.workspace.rows);
    EXPECT_EQ(back.workspace.cols, s.workspace.cols);
    EXPECT_EQ(back.target, s.target);
    EXPECT_EQ(back.initial.has_value(), s.initial.has_value());
    if (s.initial) {
      EXPECT_EQ(*back.initial, *s.initial);
    }
    EXPECT_EQ(back.robots, s.robots);
    EXPECT_EQ(back.makespan, s.makespan);
    ASSERT_EQ(back.events.size(), s.events.size());
    for (size_t i = 0; i < s.events.size(); ++i) {
      EXPECT_EQ(back.events[i].tick, s.events[i].tick);
      EXPECT_EQ(back.events[i].robot, s.events[i].robot);
      EXPECT_EQ(back.events[i].action, s.events[i].action);
      EXPECT_EQ(back.events[i].cell, s.events[i].cell);
      EXPECT_EQ(back.events[i].carry, s.events[i].carry);
    }
  }
}

TEST(ReplayHtml, HasTheStableIdsAndAnEscapedTitle) {
  const std::string page = replay_html(staircase(), "<b>&\"x\"");
  for (const char* id : {"play", "slider", "prev", "next", "speed", "tick", "ops", "ops-total",
                         "makespan", "on-grid", "view", "schedule"})
    EXPECT_NE(page.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  EXPECT_NE(page.find("&lt;b&gt;&amp;&quot;x&quot;"), std::string::npos);
  EXPECT_EQ(page.find("<b>&\"x\""), std::string::npos);
  EXPECT_EQ(page.find("@TITLE@"), std::string::npos);
  EXPECT_EQ(page.find("@SCHEDULE_JSON@"), std::string::npos);
}

TEST(ReplayHtml, SchedulesPastTheLimitsAreRefused) {
  Schedule s;
  s.workspace = Grid{1024, 1024};
  s.target = HeightMap::Zero(1024, 1024);
  EXPECT_THROW(replay_html(s, "huge"), InputError);
}

}  // namespace
}  // namespace termes::render

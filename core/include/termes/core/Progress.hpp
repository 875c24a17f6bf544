#pragma once
#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

#include <unistd.h>

namespace termes {

/// One self-overwriting line on standard error for long runs: how far, and
/// an estimate of the time left from the rate so far. Silent unless standard
/// error is a terminal, so scripts and logs never see it.
class ProgressLine {
 public:
  explicit ProgressLine(std::string label, bool enabled = ::isatty(2) != 0)
      : label_(std::move(label)), enabled_(enabled), start_(Clock::now()) {}
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { done(); }

  /// `fraction` in [0, 1] of the work done; `detail` says what is going on.
  /// Redraws at most ten times a second.
  void update(double fraction, std::string_view detail = {}) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    drawn_ = true;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::string eta = "estimating";
    if (fraction > 0.01 && fraction <= 1) {
      const double left = elapsed * (1 - fraction) / fraction;
      char buf[32];
      std::snprintf(buf, sizeof buf, "about %.0f s left", left);
      eta = buf;
    }
    const std::string what(detail);
    std::fprintf(stderr, "\r\033[K%s: %3.0f%% %s (%s)", label_.c_str(), 100 * fraction,
                 what.c_str(), eta.c_str());
    std::fflush(stderr);
  }
  /// Clears the line; later output starts on a clean line.
  void done() {
    if (!enabled_ || !drawn_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    drawn_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  bool enabled_;
  Clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace termes

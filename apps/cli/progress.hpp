// Progress of a long run on stderr (impact, sweep, calibrate): on a terminal
// one line redrawn in place, a bar with the share done and the time left;
// otherwise (a log, a pipe) a plain line at every tenth. Thread-safe: the
// sweep's workers report from their own threads.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace roughride::cli {

class ProgressBar {
 public:
  // quiet: nothing is printed. terminal: whether stderr is a terminal
  // (default: isatty); tests pass false to see the plain lines.
  explicit ProgressBar(std::string label, bool quiet = false, int terminal = -1);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // fraction in [0, 1]; note: a few words after the bar ("best 0.0123").
  void update(double fraction, const std::string& note = "");
  // Ends the bar's line (called by the destructor too).
  void finish();

 private:
  std::string label_;
  bool quiet_, terminal_, open_ = false;
  int last_tenth_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mutex_;
};

}  // namespace roughride::cli

#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace roughride::cli {

namespace {
std::string duration_text(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 90) return fmt::format("{:.0f} s", s);
  if (s < 5400) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}
}  // namespace

ProgressBar::ProgressBar(std::string label, bool quiet, int terminal)
    : label_(std::move(label)),
      quiet_(quiet),
      terminal_(terminal < 0 ? ::isatty(STDERR_FILENO) == 1 : terminal == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double fraction, const std::string& note) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  fraction = std::clamp(fraction, 0.0, 1.0);
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double left = fraction > 0 ? elapsed * (1 - fraction) / fraction : NAN;
  const std::string suffix = note.empty() ? "" : ", " + note;
  if (terminal_) {
    // At most ten redraws a second; the last one always.
    if (open_ && fraction < 1 && std::chrono::duration<double>(now - last_draw_).count() < 0.1) return;
    last_draw_ = now;
    constexpr int width = 30;
    const int filled = int(std::lround(fraction * width));
    std::cerr << fmt::format("\r\033[K{} [{}{}] {:3.0f} %, {} left{}", label_, std::string(std::size_t(filled), '#'),
                             std::string(std::size_t(width - filled), '-'), 100 * fraction, duration_text(left), suffix)
              << std::flush;
    open_ = true;
  } else {
    const int tenth = int(std::floor(fraction * 10 + 1e-9));
    if (tenth <= last_tenth_) return;
    last_tenth_ = tenth;
    std::cerr << fmt::format("{}: {:.0f} % after {}, {} left{}\n", label_, 100 * fraction, duration_text(elapsed),
                             duration_text(left), suffix);
  }
}

void ProgressBar::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (open_) std::cerr << "\n" << std::flush;
  open_ = false;
}

}  // namespace roughride::cli

#include "progress_line.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace restitution::run {

ProgressLine::ProgressLine(std::string what)
    : what_(std::move(what)),
      enabled_(isatty(STDERR_FILENO) == 1),
      start_(Clock::now()),
      phase_start_(start_),
      rate_time_(start_) {}

ProgressLine::~ProgressLine() {
  if (shown_) std::fputs("\n", stderr);
}

void ProgressLine::restart(std::string what) {
  what_ = std::move(what);
  phase_start_ = rate_time_ = Clock::now();
  rate_fraction_ = rate_ = 0;
}

void ProgressLine::update(double fraction, const std::string& detail) {
  if (!enabled_) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < 1.0 || std::chrono::duration<double>(now - last_print_).count() < 0.5) return;
  last_print_ = now;
  fraction = std::clamp(fraction, 0.0, 1.0);
  // The rate over the last stretch, smoothed: a run's pace changes (a plateau, the end phase).
  const double span = std::chrono::duration<double>(now - rate_time_).count();
  if (span > 0) {
    const double recent = (fraction - rate_fraction_) / span;
    rate_ = rate_ > 0 ? 0.7 * rate_ + 0.3 * recent : recent;
  }
  rate_time_ = now;
  rate_fraction_ = fraction;
  std::string left = "time left unknown";
  if (rate_ > 0 && fraction < 1) left = fmt::format("~{:.0f} s left", (1 - fraction) / rate_);
  std::fprintf(stderr, "\r\033[K%s: %s, %.0f%%, %.0f s elapsed, %s", what_.c_str(), detail.c_str(),
               100 * fraction, elapsed, left.c_str());
  std::fflush(stderr);
  shown_ = true;
}

}  // namespace restitution::run

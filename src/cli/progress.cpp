#include "progress.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>

#include "output.hpp"

namespace restitution::cli {
namespace {

std::atomic<int> received{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int signal) {
  received.store(signal, std::memory_order_relaxed);
}

}  // namespace

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // a second signal takes the default action: the process ends
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool interrupted() {
  return received.load(std::memory_order_relaxed) != 0;
}
int interrupt_signal() {
  return received.load(std::memory_order_relaxed);
}

ProgressLine::ProgressLine(std::string what)
    : what_(std::move(what)),
      enabled_(isatty(STDERR_FILENO) == 1 && !quiet()),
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

bool RunProgress::keep_going(const State& s) {
  if ((++polls_ & 15) == 0) {
    const double v = s.cm_velocity();  // (NaN for a soft wall in contact)
    if (v == v) line_.update(0.5 * (v / velocity_ + 1), fmt::format("{} impacts", impacts_));
  }
  return !interrupted();
}

SpectrumProgress SpectrumProgressLine::callback() {
  return [this](const char* phase, std::size_t done, std::size_t total) {
    if (phase != phase_) {
      phase_ = phase;
      line_.restart(std::string("spectrum, ") + phase);
    }
    const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1;
    line_.update(fraction, fmt::format("{} of {}", done, total));
    return !interrupted();
  };
}

}  // namespace restitution::cli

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

#pragma once
// A progress line on stderr for long runs, only when stderr is a terminal: impacts done, the
// expected total (~0.87 n, the homogeneous chain's f / n; paper Sec. III), elapsed time, ETA.
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "restitution/observer.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::cli {

// A line rewritten in place on stderr, only when stderr is a terminal: nothing in the first
// second, then at most every half second; a newline at the end if anything was shown.
class TerminalLine {
 public:
  TerminalLine() : enabled_(isatty(STDERR_FILENO) == 1), start_(Clock::now()) {}
  ~TerminalLine() {
    if (shown_) std::fputs("\n", stderr);
  }
  TerminalLine(const TerminalLine&) = delete;
  TerminalLine& operator=(const TerminalLine&) = delete;

 protected:
  using Clock = std::chrono::steady_clock;
  bool enabled() const noexcept { return enabled_; }
  // Whether to print now; `elapsed` gets the seconds since the start.
  bool due(Clock::time_point now, double& elapsed) {
    elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 1.0 || std::chrono::duration<double>(now - last_).count() < 0.5) return false;
    last_ = now;
    shown_ = true;
    return true;
  }

 private:
  bool enabled_;
  bool shown_ = false;
  Clock::time_point start_, last_{};
};

class ProgressLine : TerminalLine {
 public:
  explicit ProgressLine(std::size_t n) : expected_(0.87 * static_cast<double>(n)) {}

  void update(std::size_t impacts) {
    if (!enabled() || (impacts & 63) != 0) return;
    double elapsed = 0;
    if (!due(Clock::now(), elapsed)) return;
    const double done = static_cast<double>(impacts) / expected_;
    const double remaining = done < 1.0 ? elapsed * (1.0 - done) / done : 0.0;
    std::fprintf(stderr, "\rimpacts %zu of ~%.0f (%.0f%%), %.0f s elapsed, ~%.0f s left   ",
                 impacts, expected_, 100.0 * done, elapsed, remaining);
    std::fflush(stderr);
  }

 private:
  double expected_;
};

// The same for the general spectrum solver's phases (spectrum.hpp, SpectrumProgress): work done
// in the current phase, its total, elapsed time, the phase's ETA. At n = 10^5 the solver takes
// ~6 s on a homogeneous chain (`--solver general`), ~12-27 s on cushioned and disordered ones,
// and O(n^2) beyond.
class SpectrumProgressLine : TerminalLine {
 public:
  void update(const char* phase, std::size_t done, std::size_t total) {
    if (!enabled()) return;
    const auto now = Clock::now();
    if (phase != phase_) {  // a new phase: its own clock for the ETA
      phase_ = phase;
      phase_start_ = now;
    }
    double elapsed = 0;
    if (!due(now, elapsed)) return;
    const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1;
    const double in_phase = std::chrono::duration<double>(now - phase_start_).count();
    const double remaining =
        fraction > 0 && fraction < 1 ? in_phase * (1 - fraction) / fraction : 0;
    std::fprintf(stderr, "\rspectrum: %s %zu of %zu (%.0f%%), %.0f s elapsed, ~%.0f s left   ",
                 phase, done, total, 100.0 * fraction, elapsed, remaining);
    std::fflush(stderr);
  }
  SpectrumProgress callback() {
    return [this](const char* phase, std::size_t done, std::size_t total) {
      update(phase, done, total);
    };
  }

 private:
  const char* phase_ = nullptr;
  Clock::time_point phase_start_;
};

// The progress line as an observer of any solver.
class ProgressObserver : public Observer {
 public:
  explicit ProgressObserver(std::size_t n) : line_(n) {}
  void on_impact(const ImpactEvent& e, const State&) override { line_.update(e.p); }

 private:
  ProgressLine line_;
};

}  // namespace restitution::cli

#pragma once
// A progress line on stderr for long runs, only when stderr is a terminal: impacts done, the
// expected total (~0.87 n, the homogeneous chain's f / n; paper Sec. III), elapsed time, ETA.
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "restitution/hard_wall.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::cli {

class ProgressLine {
 public:
  explicit ProgressLine(std::size_t n)
      : expected_(0.87 * static_cast<double>(n)),
        enabled_(isatty(STDERR_FILENO) == 1),
        start_(std::chrono::steady_clock::now()) {}
  ~ProgressLine() {
    if (shown_) std::fputs("\n", stderr);
  }

  void update(std::size_t impacts) {
    if (!enabled_ || (impacts & 63) != 0) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 1.0 || std::chrono::duration<double>(now - last_).count() < 0.5) return;
    last_ = now;
    shown_ = true;
    const double done = static_cast<double>(impacts) / expected_;
    const double eta = done < 1.0 ? elapsed * (1.0 - done) / done : 0.0;
    std::fprintf(stderr, "\rimpacts %zu of ~%.0f (%.0f%%), %.0f s elapsed, ~%.0f s left   ",
                 impacts, expected_, 100.0 * done, elapsed, eta);
    std::fflush(stderr);
  }

 private:
  double expected_;
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_{};
};

// The same for the general spectrum solver's phases (spectrum.hpp, SpectrumProgress): work done
// in the current phase, its total, elapsed time, the phase's ETA. At n = 10^5 the solver takes
// ~6 s on a homogeneous chain (`--solver general`), ~12-27 s on cushioned and disordered ones,
// and O(n^2) beyond.
class SpectrumProgressLine {
 public:
  SpectrumProgressLine()
      : enabled_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}
  ~SpectrumProgressLine() {
    if (shown_) std::fputs("\n", stderr);
  }
  SpectrumProgressLine(const SpectrumProgressLine&) = delete;
  SpectrumProgressLine& operator=(const SpectrumProgressLine&) = delete;

  void update(const char* phase, std::size_t done, std::size_t total) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (phase != phase_) {  // a new phase: its own clock for the ETA
      phase_ = phase;
      phase_start_ = now;
    }
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 1.0 || std::chrono::duration<double>(now - last_).count() < 0.5) return;
    last_ = now;
    shown_ = true;
    const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1;
    const double in_phase = std::chrono::duration<double>(now - phase_start_).count();
    const double eta = fraction > 0 && fraction < 1 ? in_phase * (1 - fraction) / fraction : 0;
    std::fprintf(stderr, "\rspectrum: %s %zu of %zu (%.0f%%), %.0f s elapsed, ~%.0f s left   ",
                 phase, done, total, 100.0 * fraction, elapsed, eta);
    std::fflush(stderr);
  }
  SpectrumProgress callback() {
    return [this](const char* phase, std::size_t done, std::size_t total) {
      update(phase, done, total);
    };
  }

 private:
  bool enabled_;
  bool shown_ = false;
  const char* phase_ = nullptr;
  std::chrono::steady_clock::time_point start_, phase_start_, last_{};
};

// For runs without recorders (any precision): only the progress line.
struct ProgressObserver : NullObserver {
  ProgressLine* line = nullptr;
  template <class State>
  void on_impact(const ImpactEvent& e, const State&) {
    line->update(e.p);
  }
};

}  // namespace restitution::cli

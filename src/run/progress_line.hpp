#pragma once
// Progress of long work on stderr: one line, rewritten in place, only when stderr is a terminal:
// nothing in the first second, then at most every half second; a newline at the end if anything
// was shown. The time left comes from the observed rate: how fast the fraction done has grown
// over the last few seconds (an estimate wherever the total is: a collision's length is known
// only when its end is proved).
#include <chrono>
#include <string>

namespace restitution::run {

class ProgressLine {
 public:
  explicit ProgressLine(std::string what);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // fraction: the share done so far, in [0, 1]; detail: what it counts, e.g. "impact 4100".
  void update(double fraction, const std::string& detail);
  void restart(std::string what);  // a new phase: its own clock for the rate
  void disable() { enabled_ = false; }

 private:
  using Clock = std::chrono::steady_clock;
  std::string what_;
  bool enabled_, shown_ = false;
  Clock::time_point start_, last_print_{}, phase_start_, rate_time_;
  double rate_fraction_ = 0, rate_ = 0;  // fraction/s, smoothed over a few seconds
};

}  // namespace restitution::run

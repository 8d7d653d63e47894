#pragma once
// Progress of long work on stderr, and Ctrl-C. One line, rewritten in place, only when stderr is
// a terminal: nothing in the first second, then at most every half second; a newline at the end
// if anything was shown. The time left comes from the observed rate: how fast the fraction done
// has grown over the last few seconds (it is an estimate wherever the total is: a collision's
// length is known only when its end is proved).
//
// SIGINT and SIGTERM set a flag that the observers and callbacks below turn into a stop
// (StopReason::interrupted, or Interrupted from the spectrum solver); a second signal kills.
#include <chrono>
#include <string>

#include "restitution/observer.hpp"
#include "restitution/spectrum.hpp"
#include "run/progress_line.hpp"

namespace restitution::cli {

void install_signal_handlers();
bool interrupted();      // a SIGINT or SIGTERM has arrived
int interrupt_signal();  // which (0: none)

using run::ProgressLine;

// The progress of any solver run: impacts (or contact phases) so far, and the fraction read off
// the c.m. velocity, which climbs from -v_c towards +sqrt(eta) v_c over the collision:
// (V / v_c + 1) / 2. Stops the run when interrupted().
class RunProgress : public Observer {
 public:
  RunProgress(std::string what, double velocity) : line_(std::move(what)), velocity_(velocity) {}
  void on_impact(const ImpactEvent& e, const State&) override { impacts_ = e.p; }
  bool keep_going(const State& s) override;

 private:
  ProgressLine line_;
  double velocity_;
  std::size_t impacts_ = 0;
  unsigned polls_ = 0;
};

// The spectrum solver's callback: its phases with their own fractions; stops it when
// interrupted().
class SpectrumProgressLine {
 public:
  SpectrumProgressLine() : line_("spectrum") {}
  SpectrumProgress callback();

 private:
  ProgressLine line_;
  const char* phase_ = nullptr;
};

}  // namespace restitution::cli

#pragma once
// The control of an event loop, shared by every engine (as REBOUND's reb_simulation_integrate
// owns checkpoints, heartbeat and SIGINT for every integrator): when a periodic checkpoint is
// due, whether the observer asks to stop (the CLI's SIGINT/SIGTERM, Python's KeyboardInterrupt),
// the impact cap, and why the loop stopped. It knows no solver: the loop asks, then acts.
//
//   ImpactLoop loop(observer, max_impacts, save, checkpoint_every);  // save empty: none
//   while (true) {
//     loop.checkpoint_if_due();                    // the first at once
//     ... impact, search ...
//     if (loop.search_ended(found, receded)) break;
//     if (loop.interrupted(view) || loop.capped(impacts)) break;  // interrupted: saved first
//   }
//   result.stop_reason = loop.reason();
//
// Each question is asked where the loop asks it (the observer's keep_going() is called exactly
// once per interrupted()), so the events an observer sees do not depend on the helper.
#include <chrono>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <utility>

#include "restitution/chain.hpp"
#include "restitution/observer.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution::engine {

class ImpactLoop {
 public:
  using Save = std::function<void()>;
  static constexpr std::size_t no_cap = std::numeric_limits<std::size_t>::max();

  // `save` writes a whole checkpoint of the state at the loop's top (empty: the run writes
  // none); `checkpoint_every` is the time between two (s).
  explicit ImpactLoop(Observer* observer, std::size_t max_impacts = no_cap, Save save = {},
                      double checkpoint_every = 0.0)
      : observer_(observer),
        max_impacts_(max_impacts),
        save_(std::move(save)),
        every_(checkpoint_every) {}

  bool checkpointing() const noexcept { return static_cast<bool>(save_); }

  // Writes a checkpoint when `checkpoint_every` has passed since the last one ended; the first
  // call writes one at once, so that a run that has started always has a file to resume from.
  void checkpoint_if_due() {
    if (!checkpointing()) return;
    if (last_ &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - *last_).count() < every_)
      return;
    save_();
    last_ = std::chrono::steady_clock::now();
  }

  // The search for the next event found none: proved over (`receded`) or at its horizon.
  bool search_ended(bool found, bool receded) {
    if (found) return false;
    return stop(receded ? StopReason::receded : StopReason::horizon);
  }

  // Asks the observer whether to go on; a stop is written to the checkpoint first, so that the
  // run resumes from exactly here.
  bool interrupted(const State& view) {
    if (observer_ == nullptr || observer_->keep_going(view)) return false;
    if (checkpointing()) save_();
    return stop(StopReason::interrupted);
  }

  // `impacts` made reach the cap.
  bool capped(std::size_t impacts) {
    return impacts >= max_impacts_ && stop(StopReason::max_impacts);
  }

  // A stop the loop found itself (MD: an unstable state, its duration, ...).
  bool stop(StopReason reason) {
    reason_ = reason;
    return true;
  }

  bool stopped() const noexcept { return reason_.has_value(); }
  // Why the loop stopped (receded when it has not: a loop leaves only through a stop).
  StopReason reason() const noexcept { return reason_.value_or(StopReason::receded); }

 private:
  Observer* observer_;
  std::size_t max_impacts_;
  Save save_;
  double every_;
  std::optional<std::chrono::steady_clock::time_point> last_;
  std::optional<StopReason> reason_;
};

// The default cap on impacts, 100 (n + M / m_1) + 1000 (hard_wall.hpp's default_max_impacts
// says why it is generous): the wall solvers' max_impacts = 0.
inline std::size_t default_impact_cap(const Chain& chain) {
  const double cap =
      100.0 * (static_cast<double>(chain.size()) + chain.total_mass() / chain.masses.front()) +
      1000.0;
  return cap < 1e18 ? static_cast<std::size_t>(cap) : static_cast<std::size_t>(1e18);
}

}  // namespace restitution::engine

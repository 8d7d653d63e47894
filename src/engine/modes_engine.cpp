// The normal-mode engine of the hard wall: impact (Eq. 11), provably first return (Eq. 13),
// impact, ... until a bound proves the chain has left.
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include "engine/first_return.hpp"
#include "engine/hard_wall_engines.hpp"
#include "engine/hard_wall_run.hpp"
#include "engine/impact_loop.hpp"
#include "engine/modal_state.hpp"
#include "restitution/errors.hpp"

namespace restitution::engine {

static_assert(automatic_head == automatic_extended_modes,
              "HardWallOptions::extended_modes passes to ModalState unchanged");

namespace {

// What an observer sees of the modal state: the amplitudes at the last impact, t_ref = t_p.
template <class Real>
class ModalView final : public State {
 public:
  ModalView(const ModalState<Real>& state, const long double& time) : s_(state), time_(time) {}
  double time() const noexcept override { return static_cast<double>(time_); }
  std::size_t size() const noexcept override { return s_.size(); }
  double cm_position() const noexcept override { return s_.cm_position(); }
  double cm_velocity() const noexcept override { return s_.cm_velocity(); }
  double internal_energy() const noexcept override { return s_.internal_energy(); }
  std::span<const double> omega() const noexcept override { return s_.omega(); }
  std::complex<double> amplitude(std::size_t j) const noexcept override {
    return {s_.amplitude_re(j), s_.amplitude_im(j)};
  }
  double mode_energy(std::size_t j) const noexcept override { return s_.mode_energy(j); }

 private:
  const ModalState<Real>& s_;
  const long double& time_;
};

}  // namespace

template <class Real>
HardWallResult modes_engine(const Chain& chain, const Spectrum& spectrum,
                            const HardWallOptions& opt, Observer* observer,
                            const CheckpointHeader& header, CheckpointReader* resume) {
  ModalState<Real> state(chain, spectrum, opt.velocity, opt.extended_modes, !opt.reference);
  double energy_start = state.total_energy();
  HardWallResult result;
  // Room for a typical run (f ~ 0.87 n impacts on a homogeneous chain): growing by doubling
  // would touch twice the pages. Pages reserved but never written are never touched.
  const std::size_t expected = std::min<std::size_t>(opt.max_impacts, chain.size() + 64);
  result.impact_times.reserve(expected);
  result.impact_speeds.reserve(expected);
  long double time = 0;  // t_p, accumulated in extended precision (only records use it)
  const ModalView<Real> view(state, time);
  Real tau = 0, speed = static_cast<Real>(opt.velocity);
  const Real two_m1 = 2 * static_cast<Real>(chain.masses.front());
  Real impulse = 0;

  // A checkpoint holds the state at the top of the loop: the next impact (tau, speed) found,
  // not yet applied. Resuming there repeats nothing and skips nothing.
  // The run's own fields after the state's, for saving and resuming alike.
  const auto transfer_run = [&](auto& io) {
    io.transfer(time);
    io.transfer(tau);
    io.transfer(speed);
    io.transfer(impulse);
    io.transfer(energy_start);
    io.transfer(result.impact_times);
    io.transfer(result.impact_speeds);
    io.transfer(result.grazes);
    io.transfer(result.evaluations);
  };
  // The engine's section: its precision, the state, the run's own fields.
  const auto save = [&] {
    write_checkpoint(opt.checkpoint, header, [&](CheckpointWriter& w) {
      w.put(static_cast<std::uint32_t>(sizeof(Real)));
      state.save(w);
      transfer_run(w);
    });
  };
  if (resume != nullptr) {
    if (resume->get<std::uint32_t>() != sizeof(Real))
      resume->invalid("the checkpoint was written in another precision");
    const double fresh_energy = energy_start;
    state.load(*resume);
    transfer_run(*resume);
    require_end(*resume);
    const CheckpointReader& r = *resume;
    check_impacts(r, result.impact_times, result.impact_speeds, opt.max_impacts);
    // The clock is the last impact's (in extended precision); the next impact is ahead of it.
    r.require(result.impact_times.empty() ? time == 0
                                          : static_cast<double>(time) == result.impact_times.back(),
              "the saved clock is not at the last impact");
    r.require(tau >= 0 && std::isfinite(tau) && speed > 0 && std::isfinite(speed),
              "the saved next impact is not ahead with a positive speed");
    r.require(impulse >= 0 && std::isfinite(impulse), "the saved impulse is not finite");
    r.require(std::abs(energy_start - fresh_energy) <= 1e-12 * fresh_energy,
              "the saved initial energy is not the one its options give");
  } else if (observer) {
    observer->on_start(view);
  }
  ImpactLoop loop(observer, opt.max_impacts,
                  opt.checkpoint.empty() ? ImpactLoop::Save() : ImpactLoop::Save(save),
                  opt.checkpoint_every);

  while (true) {
    loop.checkpoint_if_due();
    const Flight<Real> flight = state.impact(tau, speed);
    time += tau;
    impulse += two_m1 * speed;
    result.impact_times.push_back(static_cast<double>(time));
    result.impact_speeds.push_back(static_cast<double>(speed));
    const ImpactEvent event{result.impact_times.size(), static_cast<double>(time),
                            static_cast<double>(speed)};
    if (observer) observer->on_impact(event, view);

    const Return<Real> next =
        first_return<Real>([&](Real t, bool accurate) { return state.jet(t, accurate); },
                           flight.start, flight.bounds, opt.max_passes);
    result.grazes += next.grazes;
    result.evaluations += next.passes;
    const bool hit = next.outcome == ReturnOutcome::impact;
    if (observer) {
      observer->on_flight(
          view, event.time,
          hit ? static_cast<double>(time + next.tau) : std::numeric_limits<double>::infinity());
    }
    if (loop.search_ended(hit, next.outcome == ReturnOutcome::receded)) break;
    tau = next.tau;
    speed = next.speed;
    // (Interrupted: saved first, resumable from exactly here.)
    if (loop.interrupted(view) || loop.capped(result.impact_times.size())) break;
  }
  result.stop_reason = loop.reason();
  result.impulse = static_cast<double>(impulse);
  result.passes = state.passes();
  finish(result, chain, opt.velocity, energy_start, state.total_energy(), state.internal_energy(),
         state.cm_velocity());
  if (observer) observer->on_finish(view);
  return result;
}

template HardWallResult modes_engine<double>(const Chain&, const Spectrum&, const HardWallOptions&,
                                             Observer*, const CheckpointHeader&, CheckpointReader*);
template HardWallResult modes_engine<long double>(const Chain&, const Spectrum&,
                                                  const HardWallOptions&, Observer*,
                                                  const CheckpointHeader&, CheckpointReader*);

}  // namespace restitution::engine

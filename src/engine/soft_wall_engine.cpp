// The soft wall's engine (soft_wall_engine.hpp): the one-sided wall as two harmonic systems,
// the free chain's modes while x_1 > 0 and those of K' = K + zeta e_1 e_1^T (wall_modes.hpp)
// while x_1 < 0, each switch found by first_return.hpp and made by the orthogonal change of
// basis between them.
#include "engine/soft_wall_engine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include "engine/first_return.hpp"
#include "engine/impact_loop.hpp"
#include "engine/mode_sums.hpp"
#include "engine/thermal_draw.hpp"
#include "engine/wall_modes.hpp"
#include "restitution/errors.hpp"

namespace restitution::engine {
namespace {

// The chain in one of its two harmonic regimes, with the switch between them.
class PiecewiseState {
 public:
  PiecewiseState(const Chain& chain, const Spectrum& free, double zeta, double velocity)
      : walls_(free, zeta / chain.masses[0]),
        mass_(chain.total_mass()),
        free_(mode_arrays<double>(free.omega, free.g, 1, free.size() - 1, chain.masses[0])),
        wall_(mode_arrays<double>(walls_.spectrum().omega, walls_.spectrum().g, 0,
                                  walls_.spectrum().size(), chain.masses[0])),
        free_omega_(free.omega) {
    // Start in contact at t = 0: x = 0, every velocity -v_c, i.e. alpha = 0 and only the free
    // c.m. mode moving, alpha'_0 = -v_c sqrt(M).
    const std::size_t n = chain.size();
    std::vector<double> a(n, 0.0), b(n, 0.0), a_wall, b_wall;
    b[0] = -velocity * std::sqrt(mass_);
    walls_.to_wall(a, b, a_wall, b_wall);
    energy0_ = 0.5 * mass_ * velocity * velocity;
    enter(true, a_wall, b_wall);
  }

  // A thermal start (thermal.hpp): free, particle 1 outside the wall, with the free basis's
  // positions a and velocities b (c.m. first: sqrt(M) Y, sqrt(M) V).
  PiecewiseState(const Chain& chain, const Spectrum& free, double zeta,
                 const std::vector<double>& a, const std::vector<double>& b)
      : walls_(free, zeta / chain.masses[0]),
        mass_(chain.total_mass()),
        free_(mode_arrays<double>(free.omega, free.g, 1, free.size() - 1, chain.masses[0])),
        wall_(mode_arrays<double>(walls_.spectrum().omega, walls_.spectrum().g, 0,
                                  walls_.spectrum().size(), chain.masses[0])),
        free_omega_(free.omega) {
    enter(false, a, b);
    energy0_ = energy();
  }

  bool in_contact() const { return contact_; }
  std::size_t size() const { return free_omega_.size(); }

  Jet<double> jet(double tau, bool accurate) {
    const ModeArrays<double>& m = modes();
    const ModeSums<double> s = accurate ? mode_sums_accurate(m, amp_, tau, phases_, 0, m.size())
                                        : mode_sums(m, amp_, tau, 0, m.size());
    return make_jet(s.derivative, tau);
  }

  const Flight<double>& flight() const { return flight_; }

  // Moves tau ahead (rotation from the accurate phases, as for an impact) and changes basis.
  void switch_at(double tau) {
    const ModeArrays<double>& m = modes();
    double delta = tau - phases_.tau;
    if (!(std::abs(m.omega_max * delta) <= kick_series_limit)) {
      mode_sums_accurate(m, amp_, tau, phases_, 0, m.size());
      delta = 0.0;
    }
    rotate_and_kick(m, amp_, phases_, delta, 0.0, 0, m.size());
    const std::size_t n = size();
    std::vector<double> a(n), b(n), a_new, b_new;
    const std::size_t offset = contact_ ? 0 : 1;
    if (!contact_) {  // the free c.m. mode: alpha_0 = sqrt(M) Y, alpha_0' = sqrt(M) V
      a[0] = std::sqrt(mass_) * (cm_position_ + cm_velocity_ * tau);
      b[0] = std::sqrt(mass_) * cm_velocity_;
    }
    for (std::size_t j = 0; j < m.size(); ++j) {
      a[j + offset] = amp_.re[j] / m.omega[j];
      b[j + offset] = amp_.im[j];
    }
    if (contact_) {
      walls_.to_free(a, b, a_new, b_new);
    } else {
      walls_.to_wall(a, b, a_new, b_new);
    }
    enter(!contact_, a_new, b_new);
  }

  double energy() const {
    long double e = contact_ ? 0.0L : 0.5L * mass_ * cm_velocity_ * cm_velocity_;
    for (std::size_t j = 0; j < amp_.re.size(); ++j) {
      e += 0.5L * (static_cast<long double>(amp_.re[j]) * amp_.re[j] +
                   static_cast<long double>(amp_.im[j]) * amp_.im[j]);
    }
    return static_cast<double>(e);
  }
  double energy0() const { return energy0_; }
  double internal_energy() const {  // free phase: all but the c.m. mode
    long double e = 0;
    for (std::size_t j = 0; j < amp_.re.size(); ++j) {
      e += 0.5L * (static_cast<long double>(amp_.re[j]) * amp_.re[j] +
                   static_cast<long double>(amp_.im[j]) * amp_.im[j]);
    }
    return static_cast<double>(e);
  }
  double cm_velocity() const { return cm_velocity_; }
  double cm_position() const { return cm_position_; }
  double total_mass() const { return mass_; }
  const std::vector<double>& free_omega() const { return free_omega_; }
  std::complex<double> amplitude(std::size_t k) const { return {amp_.re[k], amp_.im[k]}; }
  double entry_speed() const { return flight_.start.dy; }  // -xdot_1 at contact start

  // What changes during a run, for a checkpoint (the wall's modes and the mode arrays are
  // recomputed from the chain, deterministically).
  void save(CheckpointWriter& w) const { transfer(w, *this); }
  void load(CheckpointReader& r) {
    const double energy0 = energy0_;  // as the constructor found it from the options
    transfer(r, *this);
    // Every field against the chain and the others before any is used: the arrays as long as
    // the basis the phase names (the wall's n modes in contact, the n - 1 internal free ones),
    // values finite, every amplitude within the run's energy, phases on the unit circle.
    const std::size_t size = modes().size();
    for (const auto* v : {&amp_.re, &amp_.im, &phases_.cos, &phases_.sin})
      r.require_size(*v, size, "the saved state's per-mode array");
    r.require(std::abs(energy0_ - energy0) <= 1e-12 * energy0,
              "the saved initial energy is not the one its options give");
    const double amplitude = std::sqrt(2 * energy0) * 1.001;
    for (const auto* v : {&amp_.re, &amp_.im})
      r.require_within(*v, amplitude, "the saved amplitudes");
    for (const auto* v : {&phases_.cos, &phases_.sin})
      r.require_within(*v, 1.5, "the saved phases");
    r.require(!std::isinf(phases_.tau), "the saved phases' time is infinite");  // NaN: stale
    r.require_finite(cm_position_, "the saved c.m. position");
    r.require_finite(cm_velocity_, "the saved c.m. velocity");
    r.require(energy() <= energy0 * 1.001, "the saved state holds more energy than the run had");
    r.require_finite(bound_, "the saved bounds");
    for (const double b : bound_) r.require(b >= 0, "a saved bound is negative");
    const Jet<double>& j = flight_.start;
    r.require_finite(std::array<double, 9>{j.y, j.dy, j.d2y, j.scale0, j.scale1, j.scale2, j.err0,
                                           j.err1, j.err2},
                     "the saved flight");
    r.require(flight_.bounds.third >= 0 && std::isfinite(flight_.bounds.third) &&
                  !std::isnan(flight_.bounds.tau_end) &&
                  flight_.bounds.tau_end != -std::numeric_limits<double>::infinity(),
              "the saved flight's bounds are not finite");
  }

 private:
  template <class Io, class Self>
  static void transfer(Io& io, Self& s) {  // the one field list of save() and load()
    io.transfer(s.contact_);
    io.transfer(s.amp_.re);
    io.transfer(s.amp_.im);
    io.transfer(s.phases_.cos);
    io.transfer(s.phases_.sin);
    io.transfer(s.phases_.tau);
    io.transfer(s.cm_position_);
    io.transfer(s.cm_velocity_);
    io.transfer(s.energy0_);
    io.transfer(s.bound_);
    io.transfer(s.flight_);
  }
  WallModes walls_;
  double mass_;
  ModeArrays<double> free_, wall_;
  std::vector<double> free_omega_;
  bool contact_ = false;
  Amplitudes<double> amp_;
  Phases<double> phases_;
  double cm_position_ = 0, cm_velocity_ = 0, energy0_ = 0;
  std::array<double, 4> bound_{};
  Flight<double> flight_;

  const ModeArrays<double>& modes() const { return contact_ ? wall_ : free_; }
  double sign() const { return contact_ ? -1.0 : 1.0; }  // the searched coordinate y = sign x_1

  Jet<double> make_jet(const std::array<double, 4>& s, double tau) const {
    Jet<double> j;
    const double cm = contact_ ? 0.0 : cm_position_ + cm_velocity_ * tau;
    const double cm_v = contact_ ? 0.0 : cm_velocity_;
    j.y = sign() * (cm + s[0]);
    j.dy = sign() * (cm_v + s[1]);
    j.d2y = sign() * s[2];
    j.scale0 =
        contact_ ? bound_[0] : std::abs(cm_position_) + std::abs(cm_velocity_ * tau) + bound_[0];
    j.scale1 = std::abs(cm_v) + bound_[1];
    j.scale2 = bound_[2];
    return j;
  }

  // Takes positions a and velocities b in the new basis (contact: all wall modes; free: c.m.
  // first) as the state at a new reference time 0.
  void enter(bool contact, const std::vector<double>& a, const std::vector<double>& b) {
    contact_ = contact;
    const ModeArrays<double>& m = modes();
    const std::size_t offset = contact ? 0 : 1;
    if (!contact) {
      cm_position_ = a[0] / std::sqrt(mass_);
      cm_velocity_ = b[0] / std::sqrt(mass_);
    }
    amp_.re.resize(m.size());
    amp_.im.resize(m.size());
    for (std::size_t j = 0; j < m.size(); ++j) {
      amp_.re[j] = m.omega[j] * a[j + offset];
      amp_.im[j] = b[j + offset];
    }
    phases_.cos.assign(m.size(), 1.0);
    phases_.sin.assign(m.size(), 0.0);
    phases_.tau = 0.0;
    const KickSums<double> s =
        rotate_and_kick(m, amp_, phases_, 0.0, 0.0, 0, m.size());  // sums, bounds
    phases_.tau = std::numeric_limits<double>::quiet_NaN();
    bound_ = s.bound;
    flight_.start = make_jet(s.derivative, 0.0);
    flight_.bounds.third = bound_[3];
    flight_.bounds.tau_end = std::numeric_limits<double>::infinity();
    if (!contact && cm_velocity_ > 0) {  // free and receding
      flight_.bounds.tau_end = receding_time<double>(bound_[0], cm_position_, cm_velocity_);
    }
  }
};

// What an observer sees: the free modes at the last switch (t_ref), or in contact only the c.m.
// and energies.
class PiecewiseView final : public State {
 public:
  PiecewiseView(const PiecewiseState& state, const long double& time) : s_(state), time_(time) {}
  double time() const noexcept override { return static_cast<double>(time_); }
  std::size_t size() const noexcept override { return s_.size(); }
  // In contact the c.m. is not one of the modes (those of K'): NaN.
  double cm_position() const noexcept override { return free_or_nan(s_.cm_position()); }
  double cm_velocity() const noexcept override { return free_or_nan(s_.cm_velocity()); }
  double internal_energy() const noexcept override { return free_or_nan(s_.internal_energy()); }
  std::span<const double> omega() const noexcept override {
    return s_.in_contact() ? std::span<const double>{} : std::span<const double>(s_.free_omega());
  }
  std::complex<double> amplitude(std::size_t j) const noexcept override {
    return s_.in_contact() || j == 0 ? std::complex<double>{} : s_.amplitude(j - 1);
  }
  double mode_energy(std::size_t j) const noexcept override {
    if (s_.in_contact()) return 0;
    if (j == 0) return 0.5 * s_.total_mass() * s_.cm_velocity() * s_.cm_velocity();
    return 0.5 * std::norm(s_.amplitude(j - 1));
  }

 private:
  const PiecewiseState& s_;
  const long double& time_;
  double free_or_nan(double x) const noexcept {
    return s_.in_contact() ? std::numeric_limits<double>::quiet_NaN() : x;
  }
};

}  // namespace

void check_wall_stiffness(const Chain& chain, double zeta) {
  const auto [lo, hi] = std::minmax_element(chain.springs.begin(), chain.springs.end());
  const double low = 1e-12 * *lo, high = 1e12 * *hi;
  if (!(zeta >= low && zeta <= high)) {
    throw InputError("zeta", "must lie in [1e-12 k_min, 1e12 k_max] = [" + format_number(low) +
                                 ", " + format_number(high) + "] for this chain, got " +
                                 format_number(zeta));
  }
}

namespace {

// The one-sided wall in the engine's units. A checkpoint holds the state at the top of the loop
// (after a switch, before the search for the next): resuming there repeats nothing.
// `start`: a thermal initial state (its own constructor), else the paper's.
SoftWallResult piecewise_run(const Chain& chain, const Spectrum& free,
                             const SoftWallOptions& options, Observer* observer,
                             const CheckpointHeader& header, CheckpointReader* resume,
                             const PiecewiseState* start = nullptr) {
  const std::size_t max_impacts =
      options.max_impacts ? options.max_impacts : default_impact_cap(chain);
  const std::size_t max_passes = options.max_passes ? options.max_passes : 1000000;
  const bool thermal = start != nullptr;
  PiecewiseState state =
      thermal ? *start : PiecewiseState(chain, free, options.zeta, options.velocity);
  SoftWallResult r;
  r.n = chain.size();
  long double time = 0;
  const PiecewiseView view(state, time);
  // The run's own fields after the state's, for saving and resuming alike.
  const auto transfer_run = [&](auto& io) {
    io.transfer(time);
    io.transfer(r.impact_times);
    io.transfer(r.contact_ends);
    io.transfer(r.impact_speeds);
    io.transfer(r.passes);
    io.transfer(r.grazes);
  };
  // The engine's section: the state, then the run's own fields.
  const auto save = [&] {
    write_checkpoint(options.checkpoint, header, [&](CheckpointWriter& w) {
      state.save(w);
      transfer_run(w);
    });
  };
  if (resume != nullptr) {
    state.load(*resume);
    transfer_run(*resume);
    require_end(*resume);
    // The impacts against the phase: in contact the last contact has not ended yet; the clock at
    // the last switch (a contact's start or end).
    const CheckpointReader& c = *resume;
    check_impacts(c, r.impact_times, r.impact_speeds, max_impacts);
    c.require(!r.impact_times.empty() &&
                  r.contact_ends.size() + (state.in_contact() ? 1 : 0) == r.impact_times.size(),
              "the saved contacts do not match the saved impacts");
    for (std::size_t p = 0; p < r.contact_ends.size(); ++p)
      c.require(std::isfinite(r.contact_ends[p]) && r.contact_ends[p] >= r.impact_times[p] &&
                    (p + 1 == r.impact_times.size() || r.contact_ends[p] <= r.impact_times[p + 1]),
                "the saved contact ends are not between the impacts");
    const double last = state.in_contact() ? r.impact_times.back() : r.contact_ends.back();
    c.require(static_cast<double>(time) == last, "the saved clock is not at the last switch");
  } else if (thermal) {
    if (observer) observer->on_start(view);
  } else {
    r.impact_times.push_back(0.0);
    r.impact_speeds.push_back(options.velocity);
    if (observer) {
      observer->on_start(view);
      observer->on_impact({1, 0.0, options.velocity}, view);
    }
  }
  ImpactLoop loop(observer, max_impacts,
                  options.checkpoint.empty() ? ImpactLoop::Save() : ImpactLoop::Save(save),
                  options.checkpoint_every);
  while (true) {
    loop.checkpoint_if_due();
    if (loop.interrupted(view)) break;  // (saved first: resumable from exactly here)
    const Return<double> next =
        first_return<double>([&](double t, bool accurate) { return state.jet(t, accurate); },
                             state.flight().start, state.flight().bounds, max_passes);
    r.passes += next.passes + 1;  // the searches, and one pass per switch (rotation)
    r.grazes += next.grazes;
    if (loop.search_ended(next.outcome == ReturnOutcome::impact,
                          next.outcome == ReturnOutcome::receded))
      break;
    time += next.tau;
    const bool leaving = state.in_contact();
    state.switch_at(next.tau);  // O(n^2): the basis change
    if (leaving) {
      r.contact_ends.push_back(static_cast<double>(time));
    } else {
      r.impact_times.push_back(static_cast<double>(time));
      r.impact_speeds.push_back(state.entry_speed());
      if (observer) {
        observer->on_impact({r.impact_times.size(), r.impact_times.back(), r.impact_speeds.back()},
                            view);
      }
      if (loop.capped(r.impact_times.size())) break;
    }
  }
  r.stop_reason = loop.reason();
  if (thermal && !r.impact_times.empty()) {  // t = 0 is the first contact
    const double first = r.impact_times.front();
    for (double& t : r.impact_times) t -= first;
    for (double& t : r.contact_ends) t -= first;
  }
  r.collisions = r.impact_times.size();
  r.contact_time = r.contact_ends.empty() || r.impact_times.empty()
                       ? 0.0
                       : r.contact_ends.back() - r.impact_times.front();
  r.cm_velocity = state.in_contact() ? 0.0 : state.cm_velocity();
  r.eta = r.cm_velocity * r.cm_velocity / (options.velocity * options.velocity);
  r.velocity_ratio = r.cm_velocity / options.velocity;
  r.inelasticity = state.in_contact() ? 1.0 : state.internal_energy() / state.energy0();
  if (thermal) r.inelasticity = 1.0 - r.eta;  // (E_int / E_0 is not 1 - eta for a warm start)
  r.energy_error = std::abs(state.energy() / state.energy0() - 1.0);
  if (observer) observer->on_finish(view);
  return r;
}

}  // namespace

SoftWallResult soft_wall_engine(const Chain& chain, const Spectrum& free,
                                const SoftWallOptions& options, Observer* observer,
                                const CheckpointHeader& header, CheckpointReader* resume) {
  return piecewise_run(chain, free, options, observer, header, resume);
}

SoftWallResult soft_wall_thermal_engine(const Chain& chain, const Spectrum& free, double zeta,
                                        double velocity, double temperature, std::uint64_t seed,
                                        Observer* observer) {
  const std::size_t n = chain.size();
  const ThermalDraw d = draw_thermal(n - 1, temperature, seed);
  const double period = 2.0 * std::numbers::pi / free.omega[1];
  const double y =
      excursion_bound(free.g, free.omega, d, chain.masses[0]) + velocity * period * d.phase;
  std::vector<double> a(n), b(n);
  const double root_m = std::sqrt(chain.total_mass());
  a[0] = root_m * y;
  b[0] = -root_m * velocity;
  for (std::size_t j = 1; j < n; ++j) {
    a[j] = d.re[j - 1] / free.omega[j];
    b[j] = d.im[j - 1];
  }
  const PiecewiseState start(chain, free, zeta, a, b);
  SoftWallOptions options;
  options.zeta = zeta;
  options.velocity = velocity;
  const CheckpointHeader header;  // (no checkpoints: nothing to write it to)
  return piecewise_run(chain, free, options, observer, header, nullptr, &start);
}

namespace {

// The options a checkpoint keeps (not the file names), for writing and reading alike (Io:
// CheckpointWriter or CheckpointReader).
template <class Io, class Options>
void transfer_options(Io& io, Options& o) {
  io.transfer(o.zeta);
  io.transfer(o.velocity);
  io.transfer(o.max_impacts);
  io.transfer(o.max_passes);
}

// The hard wall's fields of the format's options block, in its order, at their defaults
// (hard_wall.hpp): read back as typed values (an enum or a flag out of range is refused), never
// used.
struct UnusedHardFields {
  double velocity = 1.0;
  std::uint64_t max_impacts = 0, max_passes = 0;
  Precision precision = Precision::standard;
  bool reference = false;
  HardWallEngine engine = HardWallEngine::automatic;
  std::uint64_t extended_modes = std::numeric_limits<std::uint64_t>::max();  // automatic
  double checkpoint_every = 60.0;
};
template <class Io, class Fields>
void transfer_unused(Io& io, Fields& f) {
  io.transfer(f.velocity);
  io.transfer(f.max_impacts);
  io.transfer(f.max_passes);
  io.transfer(f.precision);
  io.transfer(f.reference);
  io.transfer(f.engine);
  io.transfer(f.extended_modes);
  io.transfer(f.checkpoint_every);
}

}  // namespace

void SoftWallOptionsSection::save(CheckpointWriter& w) const {
  const UnusedHardFields unused;
  transfer_unused(w, unused);
  transfer_options(w, options_);
}

SoftWallOptions read_soft_wall_options(CheckpointReader& r, const LoadedCheckpoint& header) {
  UnusedHardFields unused;
  transfer_unused(r, unused);
  SoftWallOptions o;
  transfer_options(r, o);
  r.require_positive_finite(o.zeta, "zeta");
  r.require_positive_finite(o.velocity, "the velocity");
  try {
    engine::check_wall_stiffness(header.chain, o.zeta);
  } catch (const InputError& e) {
    r.invalid(e.what());
  }
  check_scaling(r, header, o.velocity, o.zeta);
  return o;
}

}  // namespace restitution::engine

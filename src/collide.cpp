#include "restitution/collide.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "engine/impact_loop.hpp"
#include "engine/scaling.hpp"
#include "engine/two_chains.hpp"
#include "restitution/errors.hpp"

namespace restitution {

Chain reversed(const Chain& chain) {
  Chain r = chain;
  std::reverse(r.masses.begin(), r.masses.end());
  std::reverse(r.springs.begin(), r.springs.end());
  r.name = "reversed " + chain.name;
  return r;
}

namespace {

using engine::ContactModes;
using Wide = long double;

// What an observer sees: both chains as one system; cm_velocity() is the relative c.m.
// velocity V_B - V_A (from -(v_A + v_B) towards e (v_A + v_B)), cm_position() Y_B - Y_A.
class PairView final : public State {
 public:
  PairView(const ContactModes& a, const ContactModes& b, const Wide& time)
      : a_(a), b_(b), time_(time) {}
  double time() const noexcept override { return static_cast<double>(time_); }
  std::size_t size() const noexcept override { return a_.size() + b_.size(); }
  double cm_position() const noexcept override {
    return static_cast<double>(b_.cm_position() - a_.cm_position());
  }
  double cm_velocity() const noexcept override {
    return static_cast<double>(b_.cm_velocity() - a_.cm_velocity());
  }
  double internal_energy() const noexcept override {
    return a_.internal_energy() + b_.internal_energy();
  }

 private:
  const ContactModes &a_, &b_;
  const Wide& time_;
};

std::size_t default_cap(const Chain& a, const Chain& b) {
  const double cap =
      100.0 * (static_cast<double>(a.size() + b.size()) + a.total_mass() / a.masses.back() +
               b.total_mass() / b.masses.front()) +
      1000.0;
  return cap < 1e18 ? static_cast<std::size_t>(cap) : static_cast<std::size_t>(1e18);
}

}  // namespace

CollideResult collide(const Chain& a, const Chain& b, const CollideOptions& options,
                      SpectrumSolver solver, Observer* observer) {
  validate(a);
  try {
    validate(b);
  } catch (const InputError& e) {
    throw InputError("other_" + e.field(), e.message());
  }
  const double va = options.velocity, vb = options.other_velocity;
  if (!(std::isfinite(va) && va >= 0.0)) throw InputError("velocity", "must be >= 0 and finite");
  if (!(std::isfinite(vb) && vb >= 0.0))
    throw InputError("other_velocity", "must be >= 0 and finite");
  if (!(va + vb > 0.0)) throw InputError("velocity", "the chains must approach: v_A + v_B > 0");
  const double closing = va + vb;
  // The closing speed is out of range through the larger of the two speeds.
  const std::string speed_field = va >= vb ? "velocity" : "other_velocity";
  engine::require_unscaled(a, closing, 0.0, "two chains", speed_field);
  engine::require_unscaled(b, closing, 0.0, "two chains", speed_field, "other_");
  const Chain a_from_contact = reversed(a);
  const Spectrum sa = spectrum(a_from_contact, solver), sb = spectrum(b, solver);
  ContactModes A(a_from_contact, sa, va), B(b, sb, -vb);
  if (!(std::isfinite(options.temperature) && options.temperature >= 0.0))
    throw InputError("temperature", "must be >= 0 and finite");
  const bool thermal = options.temperature > 0.0;
  if (thermal) {
    A.thermalize(options.temperature, options.seed);
    B.thermalize(options.temperature, options.seed ^ 0x5851F42D4C957F2Dull);
    const double period = 2.0 * std::numbers::pi / std::min(sa.omega[1], sb.omega[1]);
    B.shift(A.excursion_bound() + B.excursion_bound() + closing * period * A.phase());
  }
  const std::size_t cap = options.max_impacts ? options.max_impacts : default_cap(a, b);

  const double e0 = A.total_energy() + B.total_energy();
  const Wide p0 = static_cast<Wide>(A.total_mass()) * A.cm_velocity() +
                  static_cast<Wide>(B.total_mass()) * B.cm_velocity();
  const double p_scale = A.total_mass() * va + B.total_mass() * vb;
  const double ma = A.contact_mass(), mb = B.contact_mass();
  const Wide mu = static_cast<Wide>(ma) * mb / (static_cast<Wide>(ma) + mb);

  CollideResult r;
  r.n = a.size();
  r.other_n = b.size();
  Wide time = 0, tau = 0, speed = closing;
  const PairView view(A, B, time);
  const auto gap = [&](long double t, long double(&jet)[4]) {
    B.add_jet(t, 1.0, jet);
    A.add_jet(t, -1.0, jet);
  };
  const auto flight = [&](double tau_end) {
    double bound[4] = {0, 0, 0, 0};
    A.add_bounds(bound);
    B.add_bounds(bound);
    const engine::Contact next =
        engine::next_contact(gap, bound,
                             std::abs(static_cast<double>(A.cm_position())) +
                                 std::abs(static_cast<double>(B.cm_position())),
                             std::abs(static_cast<double>(A.cm_velocity())) +
                                 std::abs(static_cast<double>(B.cm_velocity())),
                             tau_end);
    r.evaluations += next.evaluations;
    r.grazes += next.grazes;
    return next;
  };
  if (thermal) {  // the approach: the c.m.s close at v_A + v_B, so the chains meet
    const engine::Contact first = flight(std::numeric_limits<double>::infinity());
    if (first.outcome != engine::ContactOutcome::contact)
      throw InputError("temperature", "no first contact found for this draw");  // (cannot happen)
    tau = first.tau;
    speed = first.speed;
    time = -tau;
  }
  if (observer) observer->on_start(view);
  engine::ImpactLoop loop(observer, cap);
  while (true) {
    const Wide impulse = 2 * mu * speed;
    A.kick(tau, -impulse);
    B.kick(tau, impulse);
    time += tau;
    r.impact_times.push_back(static_cast<double>(time));
    r.impact_speeds.push_back(static_cast<double>(speed));
    r.impact_impulses.push_back(static_cast<double>(impulse));
    if (observer) {
      observer->on_impact(
          {r.impact_times.size(), static_cast<double>(time), static_cast<double>(speed)}, view);
    }

    // The flight: the bounds are constant until the next contact.
    const double reach = A.reach() + B.reach();
    const double dy = static_cast<double>(B.cm_position() - A.cm_position());
    const double dv = static_cast<double>(B.cm_velocity() - A.cm_velocity());
    // s(tau) >= dy + dv tau - reach: with dv > 0, no contact after tau_end (none at all when
    // tau_end < 0). The reach carries a relative margin for the rounding of E_int.
    const double margin = reach * (1.0 + 1e-12) + 1e-15 * std::abs(dy);
    const double tau_end = dv > 0.0 ? (margin - dy) / dv : std::numeric_limits<double>::infinity();
    const engine::Contact next = flight(tau_end);
    if (loop.search_ended(next.outcome == engine::ContactOutcome::contact,
                          next.outcome == engine::ContactOutcome::receded) ||
        loop.interrupted(view) || loop.capped(r.impact_times.size()))
      break;
    tau = next.tau;
    speed = next.speed;
  }
  r.stop_reason = loop.reason();
  r.collisions = r.impact_times.size();
  r.contact_time = r.impact_times.back() - r.impact_times.front();
  r.velocity_a = static_cast<double>(A.cm_velocity());
  r.velocity_b = static_cast<double>(B.cm_velocity());
  r.restitution_coefficient = (r.velocity_b - r.velocity_a) / closing;
  r.eta = r.restitution_coefficient * r.restitution_coefficient;
  r.internal_energy_a = A.internal_energy();
  r.internal_energy_b = B.internal_energy();
  r.energy_error = std::abs(A.total_energy() + B.total_energy() - e0) / e0;
  const Wide p1 = static_cast<Wide>(A.total_mass()) * A.cm_velocity() +
                  static_cast<Wide>(B.total_mass()) * B.cm_velocity();
  r.momentum_error = static_cast<double>(std::abs(p1 - p0)) / p_scale;
  r.mode_energies_a = A.mode_energies();
  r.mode_energies_b = B.mode_energies();
  r.omega_a = sa.omega;
  r.omega_b = sb.omega;
  if (observer) observer->on_finish(view);
  return r;
}

}  // namespace restitution

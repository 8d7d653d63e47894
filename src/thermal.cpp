#include "restitution/thermal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/hard_wall_run.hpp"
#include "engine/impact_loop.hpp"
#include "engine/scaling.hpp"
#include "engine/two_chains.hpp"
#include "restitution/errors.hpp"
#include "restitution/stats.hpp"

namespace restitution {
namespace {

using engine::ContactModes;

class WallView final : public State {
 public:
  WallView(const ContactModes& c, const long double& time) : c_(c), time_(time) {}
  double time() const noexcept override { return static_cast<double>(time_); }
  std::size_t size() const noexcept override { return c_.size(); }
  double cm_position() const noexcept override { return static_cast<double>(c_.cm_position()); }
  double cm_velocity() const noexcept override { return static_cast<double>(c_.cm_velocity()); }
  double internal_energy() const noexcept override { return c_.internal_energy(); }

 private:
  const ContactModes& c_;
  const long double& time_;
};

}  // namespace

HardWallResult hard_wall_thermal(const Chain& chain, const Spectrum& spectrum, double velocity,
                                 double temperature, std::uint64_t seed, Observer* observer) {
  validate(chain);
  require_positive(velocity, "velocity");
  if (!(std::isfinite(temperature) && temperature >= 0.0))
    throw InputError("temperature", "must be >= 0 and finite");
  check_spectrum(chain, spectrum);
  engine::require_unscaled(chain, velocity, 0.0, "thermal states");
  ContactModes c(chain, spectrum, -velocity);
  c.thermalize(temperature, seed);
  const double period = 2.0 * std::numbers::pi / spectrum.omega[1];
  c.shift(c.excursion_bound() + velocity * period * c.phase());

  HardWallResult r;
  const double e0 = c.total_energy();
  const double two_m1 = 2.0 * chain.masses.front();
  const std::size_t cap = default_max_impacts(chain);
  long double time = 0;
  const WallView view(c, time);
  const auto jet = [&](long double t, long double(&j)[4]) { c.add_jet(t, 1.0, j); };
  const auto flight = [&](double tau_end) {
    double bound[4] = {0, 0, 0, 0};
    c.add_bounds(bound);
    const engine::Contact next =
        engine::next_contact(jet, bound, std::abs(static_cast<double>(c.cm_position())),
                             std::abs(static_cast<double>(c.cm_velocity())), tau_end);
    r.evaluations += next.evaluations;
    r.grazes += next.grazes;
    return next;
  };
  // The approach: V = -v_c < 0, so the wall is reached (no end to prove).
  engine::Contact next = flight(std::numeric_limits<double>::infinity());
  if (next.outcome != engine::ContactOutcome::contact) {
    throw InputError("temperature", "no first impact found for this draw");  // (cannot happen)
  }
  time = -next.tau;  // t = 0 is the first impact
  if (observer) observer->on_start(view);
  long double impulse = 0;
  engine::ImpactLoop loop(observer, cap);
  while (true) {
    const double speed = next.speed;
    c.kick(next.tau, two_m1 * speed);
    time += next.tau;
    impulse += two_m1 * speed;
    r.impact_times.push_back(static_cast<double>(time));
    r.impact_speeds.push_back(speed);
    if (observer)
      observer->on_impact({r.impact_times.size(), static_cast<double>(time), speed}, view);
    // x_1 >= Y + V tau - R for the free chain: none after tau_end when V > 0.
    const double y = static_cast<double>(c.cm_position()), v = static_cast<double>(c.cm_velocity());
    const double reach = c.reach() * (1.0 + 1e-12) + 1e-15 * std::abs(y);
    next = flight(v > 0.0 ? (reach - y) / v : std::numeric_limits<double>::infinity());
    if (loop.search_ended(next.outcome == engine::ContactOutcome::contact,
                          next.outcome == engine::ContactOutcome::receded) ||
        loop.interrupted(view) || loop.capped(r.impact_times.size()))
      break;
  }
  r.stop_reason = loop.reason();
  r.impulse = static_cast<double>(impulse);
  r.passes = r.evaluations;
  engine::finish(r, chain, velocity, e0, c.total_energy(), c.internal_energy(),
                 static_cast<double>(c.cm_velocity()));
  r.inelasticity = 1.0 - r.eta;  // (E_int / E_0 is not 1 - eta when the chain starts warm)
  if (observer) observer->on_finish(view);
  return r;
}

ThermalSummary summarize_thermal(const std::vector<double>& eta, const std::vector<double>& e,
                                 double temperature, double mass, double velocity) {
  ThermalSummary s;
  s.samples = eta.size();
  if (eta.empty()) return s;
  long double sum = 0, sum_e = 0;
  std::size_t above = 0;
  for (double x : eta) {
    sum += x;
    above += x > 1.0;
  }
  for (double x : e) sum_e += x;
  s.eta_mean = static_cast<double>(sum / eta.size());
  long double var = 0;
  for (double x : eta) var += (x - s.eta_mean) * (x - s.eta_mean);
  s.eta_std = eta.size() > 1 ? static_cast<double>(std::sqrt(var / (eta.size() - 1))) : 0.0;
  const double q[5] = {0.05, 0.25, 0.5, 0.75, 0.95};
  for (int i = 0; i < 5; ++i) s.eta_quantiles[i] = quantile(eta, q[i]);
  s.velocity_ratio_mean = static_cast<double>(sum_e / e.size());
  s.p_eta_above_1 = static_cast<double>(above) / static_cast<double>(eta.size());
  const double unit = std::sqrt(temperature / (mass * velocity * velocity));
  double most = -std::numeric_limits<double>::infinity();
  for (double x : e) most = std::max(most, x - 1.0);
  s.tasaki_ratio = unit > 0 ? most / unit : 0.0;
  return s;
}

}  // namespace restitution

#include "engine/scaling.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "restitution/errors.hpp"

namespace restitution::engine {
namespace {

constexpr int window = 40;   // no scaling while every k, m, zeta, v lies in [2^-40, 2^40]
constexpr int usable = 100;  // after scaling, every k, m, zeta in [2^-100, 2^100] (~1e+-30)

bool inside(double x, int exp) {
  return x >= std::ldexp(1.0, -exp) && x <= std::ldexp(1.0, exp);
}

// The even power of two that brings the geometric middle of [lo, hi] nearest 1.
int even_exponent(double lo, double hi) {
  const double middle = 0.5 * (std::log2(lo) + std::log2(hi));
  return -2 * static_cast<int>(std::lround(middle / 2));
}

// The run's scales in the caller's units must lie in [2^-1022, 2^990]: normal doubles, with room
// above for sums over 10^9 particles (an overflow would be an inf; below, records only lose
// digits to underflow, eta none).
constexpr double smallest_log = -1022, largest_log = 990;

// The results come back in the caller's units: times ~ sqrt(m/k), lengths ~ v sqrt(m/k), momenta
// ~ M v, energies ~ M v^2. Where one is no double the answer, though computed, could not be
// written: refuse the speed, with the range of speeds that works for this chain (eta does not
// depend on it).
void check_units(const Chain& chain, double velocity, const Scaling& s) {
  const double log_t = 0.5 * (s.spring_exp - s.mass_exp);  // log2 of the scaled run's unit of time
  const double log_m = std::log2(chain.total_mass());
  const double a = smallest_log, b = largest_log;
  const double lo = std::max({a - log_t, a - log_m, 0.5 * (a - log_m)});
  const double hi = std::min({b - log_t, b - log_m, 0.5 * (b - log_m)});
  const double log_v = std::log2(velocity);
  if (log_v < lo || log_v > hi) {
    // The range as powers of ten inside it.
    const auto decade = [](double log2_x, bool up) {
      const double e = log2_x * std::log10(2.0);
      return "1e" + std::to_string(static_cast<int>(up ? std::ceil(e) : std::floor(e)));
    };
    throw InputError("velocity",
                     "with these springs and masses the run's lengths, momenta or "
                     "energies in these units would be beyond double precision; "
                     "use a speed in [" +
                         decade(lo, true) + ", " + decade(hi, false) +
                         "] (eta does not depend on it), got " + format_number(velocity));
  }
  const double log_a = std::log2(chain.spacing) - (log_v + log_t);  // a / (v sqrt(m/k))
  if (log_a < a || log_a > b) {
    throw InputError("spacing", format_number(chain.spacing) +
                                    " is beyond double precision against the run's length "
                                    "scale v sqrt(m/k); choose a spacing nearer " +
                                    format_number(std::exp2(log_v + log_t)));
  }
}

}  // namespace

double Scaling::time() const noexcept {
  return std::ldexp(1.0, (spring_exp - mass_exp) / 2);
}
double Scaling::frequency() const noexcept {
  return std::ldexp(1.0, (mass_exp - spring_exp) / 2);
}
double Scaling::speed() const noexcept {
  return std::ldexp(1.0, -velocity_exp);
}
double Scaling::length() const noexcept {
  return speed() * time();
}
double Scaling::mass() const noexcept {
  return std::ldexp(1.0, -mass_exp);
}
double Scaling::energy() const noexcept {
  return mass() * speed() * speed();
}

Scaling scaling_for(const Chain& chain, double velocity, double zeta) {
  const auto [k_lo, k_hi] = std::minmax_element(chain.springs.begin(), chain.springs.end());
  const auto [m_lo, m_hi] = std::minmax_element(chain.masses.begin(), chain.masses.end());
  const bool ordinary = inside(*k_lo, window) && inside(*k_hi, window) && inside(*m_lo, window) &&
                        inside(*m_hi, window) && inside(velocity, window) &&
                        (zeta == 0.0 || inside(zeta, window));
  if (ordinary) return {};
  Scaling s;
  s.spring_exp = even_exponent(*k_lo, *k_hi);
  s.mass_exp = even_exponent(*m_lo, *m_hi);
  s.velocity_exp = -static_cast<int>(std::lround(std::log2(velocity)));
  const auto check = [&](double lo, double hi, int exp, const char* field) {
    if (!inside(std::ldexp(lo, exp), usable) || !inside(std::ldexp(hi, exp), usable)) {
      throw InputError(field, "span " + format_number(lo) + " .. " + format_number(hi) +
                                  ": more than 1e60 between the smallest and the largest, beyond "
                                  "what double precision can hold through the dynamics");
    }
  };
  check(*k_lo, *k_hi, s.spring_exp, "springs");
  check(*m_lo, *m_hi, s.mass_exp, "masses");
  check_units(chain, velocity, s);
  return s;
}

void require_unscaled(const Chain& chain, double velocity, double zeta, const std::string& what,
                      const std::string& velocity_field, const std::string& prefix) {
  const auto [k_lo, k_hi] = std::minmax_element(chain.springs.begin(), chain.springs.end());
  const auto [m_lo, m_hi] = std::minmax_element(chain.masses.begin(), chain.masses.end());
  const auto refuse = [&](const std::string& field, const std::string& got) {
    throw InputError(prefix + field, what +
                                         " run in the units given: keep every k, m, zeta and "
                                         "speed within [2^-40, 2^40] (~1e-12 .. 1e12), got " +
                                         got);
  };
  const auto span = [](double lo, double hi) {
    return lo == hi ? format_number(lo) : format_number(lo) + " .. " + format_number(hi);
  };
  if (!(inside(*k_lo, window) && inside(*k_hi, window)))
    refuse("springs", "k " + span(*k_lo, *k_hi));
  if (!(inside(*m_lo, window) && inside(*m_hi, window)))
    refuse("masses", "m " + span(*m_lo, *m_hi));
  if (zeta != 0.0 && !inside(zeta, window)) refuse("zeta", format_number(zeta));
  if (!inside(velocity, window)) refuse(velocity_field, format_number(velocity));
}

Chain scaled(const Chain& chain, const Scaling& s) {
  Chain out = chain;
  for (double& k : out.springs) k = std::ldexp(k, s.spring_exp);
  for (double& m : out.masses) m = std::ldexp(m, s.mass_exp);
  out.spacing = chain.spacing / s.length();
  return out;
}

Spectrum scaled(const Spectrum& spectrum, const Scaling& s) {
  Spectrum out = spectrum;
  const double f = s.frequency();
  for (double& w : out.omega) w /= f;
  return out;
}

// The caller's view of a scaled run's state.
class ScaledObserver::View final : public State {
 public:
  View(const State& inner, const ScaledObserver& o) : in_(inner), o_(o) {}
  double time() const noexcept override { return in_.time() * o_.s_.time(); }
  std::size_t size() const noexcept override { return in_.size(); }
  double cm_position() const noexcept override { return in_.cm_position() * o_.s_.length(); }
  double cm_velocity() const noexcept override { return in_.cm_velocity() * o_.s_.speed(); }
  double internal_energy() const noexcept override {
    return in_.internal_energy() * o_.s_.energy();
  }
  std::span<const double> omega() const noexcept override {
    return in_.omega().empty() ? std::span<const double>{} : o_.omega_;
  }
  std::complex<double> amplitude(std::size_t j) const noexcept override {
    return in_.amplitude(j) * std::sqrt(o_.s_.energy());  // E_j = |C_j|^2 / 2
  }
  double mode_energy(std::size_t j) const noexcept override {
    return in_.mode_energy(j) * o_.s_.energy();
  }
  std::span<const double> positions() const noexcept override {
    return convert(in_.positions(), o_.s_.length(), o_.positions_);
  }
  std::span<const double> velocities() const noexcept override {
    return convert(in_.velocities(), o_.s_.speed(), o_.velocities_);
  }

 private:
  const State& in_;
  const ScaledObserver& o_;
  static std::span<const double> convert(std::span<const double> x, double f,
                                         std::vector<double>& out) {
    out.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] * f;
    return out;
  }
};

void ScaledObserver::on_start(const State& state) {
  inner_->on_start(View(state, *this));
}
void ScaledObserver::on_impact(const ImpactEvent& e, const State& state) {
  inner_->on_impact({e.p, e.time * s_.time(), e.speed * s_.speed()}, View(state, *this));
}
void ScaledObserver::on_flight(const State& state, double t_begin, double t_end) {
  inner_->on_flight(View(state, *this), t_begin * s_.time(), t_end * s_.time());
}
double ScaledObserver::sample_interval() const {
  return inner_->sample_interval() / s_.time();
}
void ScaledObserver::on_sample(const State& state) {
  inner_->on_sample(View(state, *this));
}
void ScaledObserver::on_finish(const State& state) {
  inner_->on_finish(View(state, *this));
}
bool ScaledObserver::keep_going(const State& state) {
  return inner_->keep_going(View(state, *this));
}

}  // namespace restitution::engine

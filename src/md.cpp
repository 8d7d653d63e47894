#include "restitution/md.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "engine/md_integration.hpp"
#include "engine/scaling.hpp"
#include "engine/thermal_draw.hpp"
#include "restitution/errors.hpp"
#include "restitution/spectrum.hpp"

namespace restitution {

double first_particle_compliance(const Chain& chain) {
  return engine::free_chain_compliance(chain);
}

double default_md_step(const Chain& chain, const MdOptions& options) {
  return engine::with_wall(options,
                           [&](const auto& wall) { return engine::default_step(chain, wall); });
}

double expected_md_steps(const Chain& chain, const MdOptions& options) {
  return engine::with_wall(
      options, [&](const auto& wall) { return engine::expected_steps(chain, options.dt, wall); });
}

namespace engine {

// Every bond of BondKind, each against every wall of md_walls.hpp.
template MdResult run_md<HarmonicBond>(const Chain&, const HarmonicBond&, const MdOptions&,
                                       Observer*, const MdStart*);
template MdResult run_md<FpuAlphaBond>(const Chain&, const FpuAlphaBond&, const MdOptions&,
                                       Observer*, const MdStart*);
template MdResult run_md<FpuBetaBond>(const Chain&, const FpuBetaBond&, const MdOptions&, Observer*,
                                      const MdStart*);
template MdResult run_md<TodaBond>(const Chain&, const TodaBond&, const MdOptions&, Observer*,
                                   const MdStart*);
template MdResult run_md<LennardJonesBond>(const Chain&, const LennardJonesBond&, const MdOptions&,
                                           Observer*, const MdStart*);
template MdResult run_md<HertzBond>(const Chain&, const HertzBond&, const MdOptions&, Observer*,
                                    const MdStart*);

}  // namespace engine

namespace {

// A nonlinear bond's parameters, one per bond, and the chain with each spring replaced by the
// bond's stiffness at small stretch (for hertz: at the two-bead compression of speed v_c), which
// sets the default step, the caps, the stability check and the end proof's first test.
struct NonlinearBonds {
  Chain linear;
  std::vector<double> p, q;  // toda: a_i, b_i; lennard-jones: eps_i; hertz: k_H,i
};

void require_only(const MdOptions& o, BondKind kind, double value, const char* field,
                  BondKind owner) {
  if (value != 0.0 && kind != owner)
    throw InputError(field, std::string("applies only to bond ") + to_string(owner));
  if (!std::isfinite(value)) throw InputError(field, "must be finite");
  (void)o;
}

NonlinearBonds nonlinear_bonds(const Chain& chain, const MdOptions& o) {
  const BondKind b = o.bond;
  require_only(o, b, o.alpha, "alpha", BondKind::fpu_alpha);
  require_only(o, b, o.beta, "beta", BondKind::fpu_beta);
  require_only(o, b, o.toda_a, "toda_a", BondKind::toda);
  require_only(o, b, o.toda_b, "toda_b", BondKind::toda);
  require_only(o, b, o.epsilon, "epsilon", BondKind::lennard_jones);
  require_only(o, b, o.hertz_k, "hertz_k", BondKind::hertz);
  for (const auto& [value, field] : {std::pair{o.toda_a, "toda_a"},
                                     {o.toda_b, "toda_b"},
                                     {o.epsilon, "epsilon"},
                                     {o.hertz_k, "hertz_k"}}) {
    if (value < 0.0) throw InputError(field, "must be positive");
  }
  NonlinearBonds out{chain, {}, {}};
  const std::size_t bonds = chain.springs.size();
  std::vector<double>& k = out.linear.springs;
  switch (b) {
    case BondKind::harmonic:
    case BondKind::fpu_alpha:
    case BondKind::fpu_beta:
      break;
    case BondKind::toda:
      if (o.toda_a == 0.0 && o.toda_b == 0.0)
        throw InputError("toda_b", "bond toda needs toda_b (or toda_a, or both)");
      for (std::size_t i = 0; i < bonds; ++i) {
        const double a = o.toda_a > 0 ? o.toda_a : k[i] / o.toda_b;
        const double bb = o.toda_b > 0 ? o.toda_b : k[i] / o.toda_a;
        out.p.push_back(a);
        out.q.push_back(bb);
        k[i] = a * bb;
      }
      break;
    case BondKind::lennard_jones: {
      const double l2 = chain.spacing * chain.spacing;
      for (std::size_t i = 0; i < bonds; ++i) {
        out.p.push_back(o.epsilon > 0 ? o.epsilon : k[i] * l2 / 72.0);
        k[i] = 72.0 * out.p.back() / l2;
      }
      break;
    }
    case BondKind::hertz:
      for (std::size_t i = 0; i < bonds; ++i) {
        const double kh = o.hertz_k > 0 ? o.hertz_k : k[i];
        const double m1 = chain.masses[i], m2 = chain.masses[i + 1];
        const double mu = m1 * m2 / (m1 + m2);
        // mu v^2 / 2 = (2/5) k_H delta^(5/2): the compression of two beads meeting at v_c.
        const double delta = std::pow(1.25 * mu * o.velocity * o.velocity / kh, 0.4);
        out.p.push_back(kh);
        k[i] = 1.5 * kh * std::sqrt(delta);
      }
      break;
  }
  return out;
}

// The thermal draw of thermal_draw.hpp in particle coordinates: q = M^(1/2) u = sum_j e_j alpha_j
// with alpha_j = Re C_j / omega_j, alpha_j' = Im C_j, the chain D + U from the wall.
engine::MdStart thermal_start(const Chain& chain, const MdOptions& o) {
  if (!(std::isfinite(o.temperature) && o.temperature >= 0.0))
    throw InputError("temperature", "must be >= 0 and finite");
  const std::size_t n = chain.size();
  if (n > max_normal_modes_size) {
    throw InputError("n", "a thermal MD start needs the eigenvectors: n <= " +
                              std::to_string(max_normal_modes_size));
  }
  const NormalModes modes = normal_modes(chain);
  const engine::ThermalDraw d = engine::draw_thermal(n - 1, o.temperature, o.seed);
  std::vector<double> g(n);
  for (std::size_t j = 0; j < n; ++j) g[j] = modes.component(0, j);
  const double y = engine::excursion_bound(g, modes.omega, d, chain.masses[0]) +
                   o.velocity * 2.0 * std::numbers::pi / modes.omega[1] * d.phase;
  engine::MdStart start;
  start.u.assign(n, y);
  start.v.assign(n, -o.velocity);
  for (std::size_t j = 1; j < n; ++j) {
    const double a = d.re[j - 1] / modes.omega[j], b = d.im[j - 1];
    for (std::size_t i = 0; i < n; ++i) {
      const double e = modes.component(i, j) / std::sqrt(chain.masses[i]);
      start.u[i] += e * a;
      start.v[i] += e * b;
    }
  }
  return start;
}

// t = 0 at the first contact, as for the exact solvers.
MdResult from_first_contact(MdResult r) {
  if (r.impact_times.empty()) return r;
  const double first = r.impact_times.front();
  for (double& t : r.impact_times) t -= first;
  r.end_time -= first;
  return r;
}

bool nonlinear(const MdOptions& o) {
  return o.bond != BondKind::harmonic || o.alpha != 0.0 || o.beta != 0.0 || o.toda_a != 0.0 ||
         o.toda_b != 0.0 || o.epsilon != 0.0 || o.hertz_k != 0.0;
}

void check_units(const Chain& linear, const MdOptions& o) {
  engine::require_unscaled(linear, o.velocity, 0.0, "nonlinear bonds");
}

}  // namespace

void check_md_options(const Chain& chain, const MdOptions& options) {
  validate(chain);
  require_positive(options.velocity, "velocity");
  if (!nonlinear(options)) {
    const engine::Scaling scale =
        engine::scaling_for(chain, options.velocity, engine::wall_stiffness(options));
    if (scale.identity()) engine::resolved(chain, options);
    return;  // (scaled runs: md() checks them in their own units)
  }
  const NonlinearBonds bonds = nonlinear_bonds(chain, options);
  check_units(bonds.linear, options);
  engine::resolved(bonds.linear, options);
}

MdResult md(const Chain& chain, const MdOptions& options, Observer* observer) {
  validate(chain);
  require_positive(options.velocity, "velocity");
  if (nonlinear(options)) {
    const NonlinearBonds bonds = nonlinear_bonds(chain, options);
    const Chain& c = bonds.linear;
    check_units(c, options);
    const MdOptions opt = engine::resolved(c, options);
    if (options.thermal && options.bond == BondKind::hertz)
      throw InputError("temperature", "hertz beads have no harmonic modes to draw a state from");
    std::optional<engine::MdStart> start;
    if (options.thermal) start = thermal_start(c, options);
    const engine::MdStart* s = start ? &*start : nullptr;
    const double* k = chain.springs.data();
    switch (options.bond) {
      case BondKind::harmonic:
        break;
      case BondKind::fpu_alpha:
        return from_first_contact(
            engine::run_md(c, engine::FpuAlphaBond{k, options.alpha}, opt, observer, s));
      case BondKind::fpu_beta:
        return from_first_contact(
            engine::run_md(c, engine::FpuBetaBond{k, options.beta}, opt, observer, s));
      case BondKind::toda:
        return from_first_contact(
            engine::run_md(c, engine::TodaBond{bonds.p.data(), bonds.q.data()}, opt, observer, s));
      case BondKind::lennard_jones:
        return from_first_contact(engine::run_md(
            c, engine::LennardJonesBond{bonds.p.data(), chain.spacing}, opt, observer, s));
      case BondKind::hertz:
        return from_first_contact(
            engine::run_md(c, engine::HertzBond{bonds.p.data()}, opt, observer, s));
    }
  }
  const engine::Scaling scale =
      engine::scaling_for(chain, options.velocity, engine::wall_stiffness(options));
  if (scale.identity()) {
    const MdOptions opt = engine::resolved(chain, options);
    if (options.thermal) {
      const engine::MdStart start = thermal_start(chain, options);
      return from_first_contact(
          engine::run_md(chain, engine::HarmonicBond{chain.springs.data()}, opt, observer, &start));
    }
    return engine::run_md(chain, engine::HarmonicBond{chain.springs.data()}, opt, observer);
  }
  if (options.thermal) {
    throw InputError("velocity",
                     "thermal runs are in the units given: keep every k, m, zeta and v_c within "
                     "[2^-40, 2^40] (~1e-12 .. 1e12)");
  }
  // Extreme units: the same run where they are ordinary (engine/scaling.hpp).
  const Chain c = engine::scaled(chain, scale);
  MdOptions o = options;
  const double t = scale.time();
  o.velocity = std::ldexp(options.velocity, scale.velocity_exp);
  o.zeta = std::ldexp(options.zeta, scale.spring_exp);
  o.dt = options.dt / t;
  o.duration = options.duration / t;
  const MdOptions opt = engine::resolved(c, o);
  engine::ScaledObserver scaled_observer(observer, scale, {});
  MdResult r = engine::run_md(c, engine::HarmonicBond{c.springs.data()}, opt,
                              observer ? &scaled_observer : nullptr);
  for (double* x : {&r.contact_time, &r.end_time, &r.dt, &r.duration}) *x *= t;
  for (double& x : r.impact_times) x *= t;
  for (double& x : r.impact_speeds) x *= scale.speed();
  return r;
}

}  // namespace restitution

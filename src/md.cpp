#include "restitution/md.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "engine/md_integration.hpp"
#include "engine/scaling.hpp"
#include "restitution/errors.hpp"
#include "restitution/spectrum.hpp"

namespace restitution {

double first_particle_compliance(const Chain& chain) {
  return std::sqrt(chain.masses[0]) * first_particle_response(chain)[0];
}

double default_md_step(const Chain& chain, const MdOptions& options) {
  double k_max = *std::max_element(chain.springs.begin(), chain.springs.end());
  if (options.wall != WallKind::hard) k_max = std::max(k_max, options.zeta);
  const double m_min = *std::min_element(chain.masses.begin(), chain.masses.end());
  return 0.001 * std::sqrt(m_min / k_max);
}

double expected_md_steps(const Chain& chain, const MdOptions& options) {
  // The contact of a homogeneous chain lasts T ~ 2 n sqrt(m/k); the slowest sound speed and the
  // heaviest mass bound it for any chain (a soft wall adds its own time scale, pi sqrt(M/zeta)).
  const double m_max = *std::max_element(chain.masses.begin(), chain.masses.end());
  const double k_min = *std::min_element(chain.springs.begin(), chain.springs.end());
  double contact = 2.0 * static_cast<double>(chain.size()) * std::sqrt(m_max / k_min);
  if (options.wall != WallKind::hard && options.zeta > 0)
    contact += std::numbers::pi * std::sqrt(chain.total_mass() / options.zeta);
  return 2.0 * contact / options.dt;
}

namespace engine {

MdOptions resolved(const Chain& chain, const MdOptions& options) {
  validate(chain);
  MdOptions out = options;
  require_positive(out.velocity, "velocity");
  if (out.wall == WallKind::hard && out.zeta != 0.0) {
    throw InputError("zeta", "applies only to soft walls (wall soft or well)");
  }
  if (out.wall != WallKind::hard && !(std::isfinite(out.zeta) && out.zeta > 0.0)) {
    throw InputError("zeta", "a soft wall needs a positive finite stiffness zeta");
  }
  if (out.dt == 0.0) out.dt = default_md_step(chain, out);
  require_positive(out.dt, "dt");
  if (!std::isfinite(out.duration) || out.duration < 0.0)
    throw InputError("duration", "must be positive and finite");
  // Runs that cannot finish within the caps are refused before any O(n) work beyond this.
  const double expected = expected_md_steps(chain, out);
  if (!(expected <= static_cast<double>(max_md_steps))) {
    // The knob to turn: the step if given, else what made the default one small (a stiff wall)
    // or the run long (the chain's size).
    const double k_max = *std::max_element(chain.springs.begin(), chain.springs.end());
    const char* field = options.dt > 0                                   ? "dt"
                        : out.wall != WallKind::hard && out.zeta > k_max ? "zeta"
                                                                         : "n";
    throw InputError(field, "the collision needs ~" + format_number(std::ceil(expected)) +
                                " steps of dt = " + format_number(out.dt) + ", more than " +
                                format_number(static_cast<double>(max_md_steps)) +
                                "; use a larger dt, or the exact solvers (hard, soft)");
  }
  const double work = expected * static_cast<double>(chain.size());
  if (!(work <= max_md_particle_steps)) {
    throw InputError("n", "an MD run of this chain needs ~" + format_number(work) +
                              " particle-steps (~" + format_number(std::ceil(work * 1e-9 / 3600)) +
                              " h at 1 ns each), more than " +
                              format_number(max_md_particle_steps) +
                              "; the exact solvers (hard, soft) take O(n^2) instead");
  }
  if (out.duration == 0.0) {
    if (out.wall == WallKind::well) {
      const Spectrum s = wall_spectrum(chain, out.zeta);
      out.duration = std::acos(-1.0) / s.omega[0];  // half a period of the lowest mode
    } else {
      const double m_max = *std::max_element(chain.masses.begin(), chain.masses.end());
      const double k_min = *std::min_element(chain.springs.begin(), chain.springs.end());
      out.duration =
          100.0 * (2.0 * static_cast<double>(chain.size()) * std::sqrt(m_max / k_min) + 10.0);
    }
  }
  // Euler-Cromer and velocity Verlet are stable for dt omega < 2 on every mode; the stiffest is
  // that of K' where a wall spring acts (soft, well). Beyond it the energy grows geometrically.
  const double omega_max = highest_frequency(chain, out.wall == WallKind::hard ? 0.0 : out.zeta);
  const double limit = 2.0 / omega_max;
  if (!(out.dt < limit)) {
    throw InputError(
        "dt", "must be below the stability limit 2 / omega_max = " + format_number(limit) +
                  " of this chain" + (out.wall == WallKind::hard ? "" : " and wall") + ", got " +
                  format_number(out.dt));
  }
  if (out.impact == ImpactRule::automatic) {
    out.impact =
        out.integrator == Integrator::euler_cromer ? ImpactRule::step_end : ImpactRule::located;
  }
  if (out.energy_every == 0) out.energy_every = 1;
  if (out.end_check_every == 0) out.end_check_every = 1;
  return out;
}

template MdResult run_md<HarmonicBond>(const Chain&, const HarmonicBond&, const MdOptions&,
                                       Observer*);

}  // namespace engine

MdResult md(const Chain& chain, const MdOptions& options, Observer* observer) {
  validate(chain);
  require_positive(options.velocity, "velocity");
  const engine::Scaling scale =
      engine::scaling_for(chain, options.velocity,
                          options.wall != WallKind::hard && options.zeta > 0 ? options.zeta : 0.0);
  if (scale.identity()) {
    const MdOptions opt = engine::resolved(chain, options);
    return engine::run_md(chain, engine::HarmonicBond{chain.springs.data()}, opt, observer);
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

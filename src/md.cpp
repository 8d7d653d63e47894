#include "restitution/md.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "restitution/errors.hpp"
#include "restitution/spectrum.hpp"

namespace restitution {

const char* to_string(Integrator integrator) noexcept {
  return integrator == Integrator::euler_cromer ? "euler-cromer" : "velocity-verlet";
}

const char* to_string(ImpactRule rule) noexcept {
  switch (rule) {
    case ImpactRule::automatic:
      return "automatic";
    case ImpactRule::located:
      return "located";
    case ImpactRule::step_end:
      return "step-end";
  }
  return "unknown";
}

const char* to_string(WallKind wall) noexcept {
  switch (wall) {
    case WallKind::hard:
      return "hard";
    case WallKind::soft:
      return "soft";
    case WallKind::well:
      return "well";
  }
  return "unknown";
}

const char* to_string(MdStop stop) noexcept {
  switch (stop) {
    case MdStop::receded:
      return "receded";
    case MdStop::duration:
      return "duration";
    case MdStop::horizon:
      return "horizon";
  }
  return "unknown";
}

double first_particle_compliance(const Chain& chain) {
  return std::sqrt(chain.masses[0]) * first_particle_response(chain)[0];
}

double default_md_step(const Chain& chain, const MdOptions& options) {
  double k_max = *std::max_element(chain.springs.begin(), chain.springs.end());
  if (options.wall != WallKind::hard) k_max = std::max(k_max, options.zeta);
  const double m_min = *std::min_element(chain.masses.begin(), chain.masses.end());
  return 0.001 * std::sqrt(m_min / k_max);
}

MdOptions resolved(const Chain& chain, const MdOptions& options) {
  validate(chain);
  MdOptions out = options;
  if (!std::isfinite(out.velocity) || out.velocity <= 0)
    throw InputError("velocity", "must be positive and finite");
  if (out.wall == WallKind::hard && out.zeta != 0.0) {
    throw InputError("zeta", "applies only to soft walls (wall soft or well)");
  }
  if (out.wall != WallKind::hard && !(std::isfinite(out.zeta) && out.zeta > 0.0)) {
    throw InputError("zeta", "a soft wall needs a positive finite stiffness zeta");
  }
  if (out.dt == 0.0) out.dt = default_md_step(chain, out);
  if (!std::isfinite(out.dt) || out.dt <= 0.0)
    throw InputError("dt", "must be positive and finite");
  if (!std::isfinite(out.duration) || out.duration < 0.0)
    throw InputError("duration", "must be positive and finite");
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
  if (out.impact == ImpactRule::automatic) {
    out.impact =
        out.integrator == Integrator::euler_cromer ? ImpactRule::step_end : ImpactRule::located;
  }
  if (out.energy_every == 0) out.energy_every = 1;
  if (out.end_check_every == 0) out.end_check_every = 1;
  return out;
}

MdResult run_md(const Chain& chain, const MdOptions& options, MdObserver* observer) {
  validate(chain);
  return run_md_with(chain, HarmonicBond{chain.springs.data()}, options, observer);
}

template MdResult run_md_with<HarmonicBond>(const Chain&, const HarmonicBond&, const MdOptions&,
                                            MdObserver*);

}  // namespace restitution

#include "restitution/md.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/md_integration.hpp"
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

template MdResult run_md<HarmonicBond>(const Chain&, const HarmonicBond&, const MdOptions&,
                                       Observer*);

}  // namespace engine

MdResult md(const Chain& chain, const MdOptions& options, Observer* observer) {
  const MdOptions opt = engine::resolved(chain, options);
  return engine::run_md(chain, engine::HarmonicBond{chain.springs.data()}, opt, observer);
}

}  // namespace restitution

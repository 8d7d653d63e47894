#pragma once
// MD's options with their automatic values filled in and checked (md.hpp), before any O(n) work
// beyond a static solve: the step, the caps, the stability limit, the duration, the impact rule.
// What depends on the wall comes from its evaluator (md_walls.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/md_walls.hpp"
#include "restitution/chain.hpp"
#include "restitution/errors.hpp"
#include "restitution/md.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::engine {

// The paper's step, 0.001 sqrt(m/k), with the lightest mass and the stiffest spring (or wall).
template <class Wall>
double default_step(const Chain& chain, const Wall& wall) {
  double k_max = *std::max_element(chain.springs.begin(), chain.springs.end());
  if constexpr (Wall::stiff) k_max = std::max(k_max, wall.zeta);
  const double m_min = *std::min_element(chain.masses.begin(), chain.masses.end());
  return 0.001 * std::sqrt(m_min / k_max);
}

// The contact of a homogeneous chain lasts T ~ 2 n sqrt(m/k); the slowest sound speed and the
// heaviest mass bound it for any chain (a stiff wall adds its own time scale, pi sqrt(M/zeta)).
// The steps of dt it takes: twice that.
template <class Wall>
double expected_steps(const Chain& chain, double dt, const Wall& wall) {
  const double m_max = *std::max_element(chain.masses.begin(), chain.masses.end());
  const double k_min = *std::min_element(chain.springs.begin(), chain.springs.end());
  double contact = 2.0 * static_cast<double>(chain.size()) * std::sqrt(m_max / k_min);
  if constexpr (Wall::stiff) {
    if (wall.zeta > 0) contact += std::numbers::pi * std::sqrt(chain.total_mass() / wall.zeta);
  }
  return 2.0 * contact / dt;
}

// The wall's stiffness where it has a positive one, else 0 (for the unit scaling).
template <class Wall>
double stiffness_of(const Wall& wall) {
  if constexpr (Wall::stiff) {
    if (wall.zeta > 0) return wall.zeta;
  }
  return 0.0;
}

inline double wall_stiffness(const MdOptions& options) {
  return with_wall(options, [](const auto& wall) { return stiffness_of(wall); });
}

template <class Wall>
MdOptions resolved(const Chain& chain, const MdOptions& options, const Wall& wall) {
  validate(chain);
  MdOptions out = options;
  require_positive(out.velocity, "velocity");
  if constexpr (!Wall::stiff) {
    if (out.zeta != 0.0) throw InputError("zeta", "applies only to soft walls (wall soft or well)");
  } else if (!(std::isfinite(out.zeta) && out.zeta > 0.0)) {
    throw InputError("zeta", "a soft wall needs a positive finite stiffness zeta");
  }
  if (out.dt == 0.0) out.dt = default_step(chain, wall);
  require_positive(out.dt, "dt");
  if (!std::isfinite(out.duration) || out.duration < 0.0)
    throw InputError("duration", "must be positive and finite");
  // Runs that cannot finish within the caps are refused before any O(n) work beyond this.
  const double expected = expected_steps(chain, out.dt, wall);
  if (!(expected <= static_cast<double>(max_md_steps))) {
    // The knob to turn: the step if given, else what made the default one small (a stiff wall)
    // or the run long (the chain's size).
    const double k_max = *std::max_element(chain.springs.begin(), chain.springs.end());
    const char* field = options.dt > 0                              ? "dt"
                        : Wall::stiff && stiffness_of(wall) > k_max ? "zeta"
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
    if constexpr (!Wall::lets_go) {
      out.duration = wall.default_duration(chain);
    } else {
      const double m_max = *std::max_element(chain.masses.begin(), chain.masses.end());
      const double k_min = *std::min_element(chain.springs.begin(), chain.springs.end());
      out.duration =
          100.0 * (2.0 * static_cast<double>(chain.size()) * std::sqrt(m_max / k_min) + 10.0);
    }
  }
  // Euler-Cromer and velocity Verlet are stable for dt omega < 2 on every mode; the stiffest is
  // that of K' where a wall spring acts (stiff walls). Beyond it the energy grows geometrically.
  const double omega_max = highest_frequency(chain, stiffness_of(wall));
  const double limit = 2.0 / omega_max;
  if (!(out.dt < limit)) {
    throw InputError("dt", "must be below the stability limit 2 / omega_max = " +
                               format_number(limit) + " of this chain" +
                               (Wall::stiff ? " and wall" : "") + ", got " + format_number(out.dt));
  }
  if (out.impact == ImpactRule::automatic) {
    out.impact =
        out.integrator == Integrator::euler_cromer ? ImpactRule::step_end : ImpactRule::located;
  }
  if (out.energy_every == 0) out.energy_every = 1;
  if (out.end_check_every == 0) out.end_check_every = 1;
  return out;
}

// The options with their automatic values filled in (md.hpp); InputError for bad ones.
inline MdOptions resolved(const Chain& chain, const MdOptions& options) {
  return with_wall(options,
                   [&](const auto& wall) { return engine::resolved(chain, options, wall); });
}

}  // namespace restitution::engine

#include "restitution/soft_wall.hpp"

#include <cmath>
#include <numbers>
#include <optional>

#include "engine/checkpoint_io.hpp"
#include "engine/scaling.hpp"
#include "engine/soft_wall_engine.hpp"
#include "engine/wall_modes.hpp"
#include "restitution/checkpoint.hpp"
#include "restitution/errors.hpp"

namespace restitution {

void check_wall_stiffness(const Chain& chain, double zeta) {
  engine::check_wall_stiffness(chain, zeta);
}

namespace {

using engine::CheckpointHeader;
using engine::CheckpointReader;
using engine::LoadedCheckpoint;
using engine::scaled;
using engine::Scaling;
using engine::scaling_for;

// The run of these options, fresh or resumed (`resume` after the options' section), in the
// engine's units.
SoftWallResult run(const Chain& chain, const Spectrum& free, const Scaling& scale,
                   const SoftWallOptions& options, Observer* observer, CheckpointReader* resume) {
  // One run at a time on a checkpoint file, for the whole run (checkpoint.hpp).
  std::optional<CheckpointLock> lock;
  if (!options.checkpoint.empty()) lock.emplace(options.checkpoint);
  const engine::SoftWallOptionsSection options_section(options);
  CheckpointHeader h;
  h.solver = engine::soft_wall_solver;
  h.chain = &chain;
  h.spectrum = &free;
  h.scaling = scale;
  h.options = &options_section;
  if (scale.identity()) return engine::soft_wall_engine(chain, free, options, observer, h, resume);
  // Extreme units: the same run where they are ordinary.
  SoftWallOptions o = options;
  o.zeta = std::ldexp(options.zeta, scale.spring_exp);
  o.velocity = std::ldexp(options.velocity, scale.velocity_exp);
  engine::ScaledObserver scaled_observer(observer, scale, free.omega);
  SoftWallResult r = engine::soft_wall_engine(scaled(chain, scale), scaled(free, scale), o,
                                              observer ? &scaled_observer : nullptr, h, resume);
  const double t = scale.time(), v = scale.speed();
  r.contact_time *= t;
  for (auto* times : {&r.impact_times, &r.contact_ends})
    for (double& x : *times) x *= t;
  r.cm_velocity *= v;
  for (double& x : r.impact_speeds) x *= v;
  return r;
}

}  // namespace

SoftWallResult soft_wall(const Chain& chain, const Spectrum& free, const SoftWallOptions& options,
                         Observer* observer) {
  validate(chain);
  check_spectrum(chain, free);
  require_positive(options.zeta, "zeta");
  require_positive(options.velocity, "velocity");
  check_wall_stiffness(chain, options.zeta);
  if (!options.checkpoint.empty()) require_positive(options.checkpoint_every, "checkpoint_every");
  return run(chain, free, scaling_for(chain, options.velocity, options.zeta), options, observer,
             nullptr);
}

SoftWallResult soft_wall_thermal(const Chain& chain, const Spectrum& free, double zeta,
                                 double velocity, double temperature, std::uint64_t seed,
                                 Observer* observer) {
  validate(chain);
  check_spectrum(chain, free);
  require_positive(zeta, "zeta");
  require_positive(velocity, "velocity");
  check_wall_stiffness(chain, zeta);
  if (!(std::isfinite(temperature) && temperature >= 0.0))
    throw InputError("temperature", "must be >= 0 and finite");
  engine::require_unscaled(chain, velocity, zeta, "thermal states");
  return engine::soft_wall_thermal_engine(chain, free, zeta, velocity, temperature, seed, observer);
}

SoftWallResult resume_soft_wall(const std::filesystem::path& file,
                                const std::filesystem::path& checkpoint, double checkpoint_every,
                                Observer* observer) {
  CheckpointReader reader(file);
  LoadedCheckpoint loaded;
  engine::read_header(reader, loaded);
  engine::require_solver(reader, loaded, engine::soft_wall_solver);
  SoftWallOptions options = engine::read_soft_wall_options(reader, loaded);
  options.checkpoint = checkpoint.empty() ? file : checkpoint;
  if (checkpoint_every > 0) options.checkpoint_every = checkpoint_every;
  return run(loaded.chain, loaded.spectrum, loaded.scaling, options, observer, &reader);
}

WellResult harmonic_well(const Chain& chain, const Spectrum& free, double zeta) {
  validate(chain);
  check_spectrum(chain, free);
  require_positive(zeta, "zeta");
  check_wall_stiffness(chain, zeta);
  if (const Scaling scale = scaling_for(chain, 1.0, zeta); !scale.identity()) {
    WellResult r = harmonic_well(scaled(chain, scale), scaled(free, scale),
                                 std::ldexp(zeta, scale.spring_exp));
    r.half_period *= scale.time();
    r.lowest_frequency *= scale.frequency();
    return r;
  }
  const engine::WallModes walls(free, zeta / chain.masses[0]);
  const Spectrum& s = walls.spectrum();
  WellResult r;
  r.n = chain.size();
  r.lowest_frequency = s.omega[0];
  r.half_period = std::numbers::pi / s.omega[0];
  // v = sum_j c_j^2 cos(phi_j), phi_j = omega'_j t_half; 1 - v = 2 sum c_j^2 sin^2(phi_j / 2) and
  // 1 + v = 2 sum c_j^2 cos^2(phi_j / 2) carry no cancellation, so 1 - eta = (1 - v)(1 + v) keeps
  // its digits when it is tiny (zeta -> 0).
  long double one_minus = 0, one_plus = 0;
  for (std::size_t j = 0; j < s.size(); ++j) {
    const long double c2 =
        static_cast<long double>(walls.overlap(j, 0)) * walls.overlap(j, 0);  // (e'_j . e_cm)^2
    const long double half = 0.5L * s.omega[j] * r.half_period;
    one_minus += 2 * c2 * std::sin(half) * std::sin(half);
    one_plus += 2 * c2 * std::cos(half) * std::cos(half);
    if (j == 0) r.cm_weight = static_cast<double>(c2);
  }
  const long double v = one_plus - 1;  // = sum c_j^2 cos(phi_j), -V/v_c ~ 1 - ...
  r.velocity_ratio = static_cast<double>(-v);
  r.eta = static_cast<double>(v * v);
  r.inelasticity = static_cast<double>(one_minus * one_plus);
  return r;
}

}  // namespace restitution

#include "restitution/hard_wall.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "engine/hard_wall_engines.hpp"
#include "engine/scaling.hpp"
#include "restitution/checkpoint.hpp"
#include "restitution/errors.hpp"
#include "restitution/stats.hpp"

namespace restitution {
namespace engine {

HardWallOptions resolved(const HardWallOptions& options, const Chain& chain) {
  HardWallOptions out = options;
  if (out.max_impacts == 0) out.max_impacts = default_max_impacts(chain);
  if (out.max_passes == 0) out.max_passes = 1000000;
  if (out.engine == HardWallEngine::automatic) {
    out.engine = chain.size() >= convolution_crossover && out.precision == Precision::standard &&
                         !out.reference
                     ? HardWallEngine::convolution
                     : HardWallEngine::modes;
  }
  return out;
}

void finish(HardWallResult& result, const Chain& chain, double velocity, double energy_start,
            double energy_end, double internal_energy, double cm_velocity) {
  result.n = chain.size();
  result.collisions = result.impact_times.size();
  result.contact_time = result.impact_times.back() - result.impact_times.front();
  result.cm_velocity = cm_velocity;
  result.eta = (cm_velocity * cm_velocity) / (velocity * velocity);
  result.velocity_ratio = cm_velocity / velocity;
  result.inelasticity = internal_energy / energy_start;
  result.energy_error = std::abs(energy_end - energy_start) / energy_start;
  // (Sized once and moved into median, whose freed buffer the speeds' copy then reuses: fresh
  // pages are the expensive part of a small run.)
  std::vector<double> intervals(result.impact_times.size() - 1);
  for (std::size_t p = 1; p < result.impact_times.size(); ++p) {
    intervals[p - 1] = result.impact_times[p] - result.impact_times[p - 1];
  }
  result.plateau_interval = median(std::move(intervals));
  result.plateau_speed = median(result.impact_speeds);
  result.lambda = result.plateau_interval / std::sqrt(chain.masses.front() / chain.springs.front());
  result.kappa = result.plateau_speed / velocity;
}

}  // namespace engine

std::size_t default_max_impacts(const Chain& chain) {
  const double cap =
      100.0 * (static_cast<double>(chain.size()) + chain.total_mass() / chain.masses.front()) +
      1000.0;
  return cap < 1e18 ? static_cast<std::size_t>(cap) : static_cast<std::size_t>(1e18);
}

namespace {

// The run the header describes, fresh or resumed: in the engine's units (scaled when the inputs
// are extreme), the result converted back.
HardWallResult run(const engine::CheckpointHeader& h, Observer* observer,
                   engine::CheckpointReader* resume) {
  const HardWallOptions& opt = h.hard;
  // One run at a time on a checkpoint file, for the whole run (checkpoint.hpp).
  std::optional<CheckpointLock> lock;
  if (!opt.checkpoint.empty()) lock.emplace(opt.checkpoint);
  const auto dispatch = [&](const Chain& c, const Spectrum& s, const HardWallOptions& o,
                            Observer* obs) {
    if (o.engine == HardWallEngine::convolution)
      return engine::convolution_engine(c, s, o, obs, h, resume);
    return o.precision == Precision::extended
               ? engine::modes_engine<long double>(c, s, o, obs, h, resume)
               : engine::modes_engine<double>(c, s, o, obs, h, resume);
  };
  const engine::Scaling& scale = h.scaling;
  if (scale.identity()) return dispatch(*h.chain, *h.spectrum, opt, observer);
  // Extreme springs, masses or speed: the same run in units where they are ordinary.
  HardWallOptions o = opt;
  o.velocity = std::ldexp(opt.velocity, scale.velocity_exp);
  engine::ScaledObserver scaled_observer(observer, scale, h.spectrum->omega);
  HardWallResult r = dispatch(engine::scaled(*h.chain, scale), engine::scaled(*h.spectrum, scale),
                              o, observer ? &scaled_observer : nullptr);
  const double t = scale.time(), v = scale.speed();
  r.contact_time *= t;
  r.plateau_interval *= t;
  for (double& x : r.impact_times) x *= t;
  r.cm_velocity *= v;
  r.plateau_speed *= v;
  for (double& x : r.impact_speeds) x *= v;
  r.impulse *= scale.mass() * v;
  return r;
}

}  // namespace

HardWallResult hard_wall(const Chain& chain, const Spectrum& spectrum,
                         const HardWallOptions& options, Observer* observer) {
  validate(chain);
  check_spectrum(chain, spectrum);
  require_positive(options.velocity, "velocity");
  if (options.engine == HardWallEngine::convolution) {
    if (options.precision == Precision::extended)
      throw InputError("engine", "convolution runs in double precision");
    if (options.reference) throw InputError("engine", "convolution has no reference search");
    if (chain.size() < 2) throw InputError("n", "the convolution engine needs n >= 2");
  }
  if (!options.checkpoint.empty()) require_positive(options.checkpoint_every, "checkpoint_every");
  engine::CheckpointHeader header;
  header.solver = "hard";
  header.chain = &chain;
  header.spectrum = &spectrum;
  header.hard = engine::resolved(options, chain);
  header.scaling = engine::scaling_for(chain, header.hard.velocity);
  return run(header, observer, nullptr);
}

HardWallEngine chosen_engine(const Chain& chain, const HardWallOptions& options) {
  return engine::resolved(options, chain).engine;
}

HardWallResult resume_hard_wall(const std::filesystem::path& file,
                                const std::filesystem::path& checkpoint, double checkpoint_every,
                                Observer* observer) {
  engine::CheckpointReader reader(file);
  engine::LoadedCheckpoint loaded;
  engine::read_header(reader, loaded);
  if (loaded.header.solver != "hard")
    throw InputError("--resume",
                     file.string() + " is a checkpoint of `" + loaded.header.solver + "`");
  loaded.header.hard.checkpoint = checkpoint.empty() ? file : checkpoint;
  if (checkpoint_every > 0) loaded.header.hard.checkpoint_every = checkpoint_every;
  return run(loaded.header, observer, &reader);
}

}  // namespace restitution

#include "restitution/hard_wall.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "engine/hard_wall_engines.hpp"
#include "engine/hard_wall_run.hpp"
#include "engine/impact_loop.hpp"
#include "engine/scaling.hpp"
#include "restitution/checkpoint.hpp"
#include "restitution/errors.hpp"

namespace restitution {

std::size_t default_max_impacts(const Chain& chain) {
  return engine::default_impact_cap(chain);
}

namespace {

// The run of these resolved options, fresh or resumed (`resume` after the options' section): in
// the engine's units (scaled when the inputs are extreme), the result converted back.
HardWallResult run(const Chain& chain, const Spectrum& spectrum, const engine::Scaling& scale,
                   const HardWallOptions& opt, Observer* observer,
                   engine::CheckpointReader* resume) {
  // One run at a time on a checkpoint file, for the whole run (checkpoint.hpp).
  std::optional<CheckpointLock> lock;
  if (!opt.checkpoint.empty()) lock.emplace(opt.checkpoint);
  const engine::HardWallOptionsSection options_section(opt);
  engine::CheckpointHeader h;
  h.solver = engine::hard_wall_solver;
  h.chain = &chain;
  h.spectrum = &spectrum;
  h.scaling = scale;
  h.options = &options_section;
  const auto dispatch = [&](const Chain& c, const Spectrum& s, const HardWallOptions& o,
                            Observer* obs) {
    if (o.engine == HardWallEngine::convolution)
      return engine::convolution_engine(c, s, o, obs, h, resume);
    return o.precision == Precision::extended
               ? engine::modes_engine<long double>(c, s, o, obs, h, resume)
               : engine::modes_engine<double>(c, s, o, obs, h, resume);
  };
  if (scale.identity()) return dispatch(chain, spectrum, opt, observer);
  // Extreme springs, masses or speed: the same run in units where they are ordinary.
  HardWallOptions o = opt;
  o.velocity = std::ldexp(opt.velocity, scale.velocity_exp);
  engine::ScaledObserver scaled_observer(observer, scale, spectrum.omega);
  HardWallResult r = dispatch(engine::scaled(chain, scale), engine::scaled(spectrum, scale), o,
                              observer ? &scaled_observer : nullptr);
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
  const HardWallOptions opt = engine::resolved(options, chain);
  return run(chain, spectrum, engine::scaling_for(chain, opt.velocity), opt, observer, nullptr);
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
  engine::require_solver(reader, loaded, engine::hard_wall_solver);
  HardWallOptions options = engine::read_hard_wall_options(reader, loaded);
  options.checkpoint = checkpoint.empty() ? file : checkpoint;
  if (checkpoint_every > 0) options.checkpoint_every = checkpoint_every;
  return run(loaded.chain, loaded.spectrum, loaded.scaling, options, observer, &reader);
}

}  // namespace restitution

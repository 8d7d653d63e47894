#include "engine/hard_wall_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/impact_loop.hpp"
#include "restitution/stats.hpp"

namespace restitution::engine {

HardWallOptions resolved(const HardWallOptions& options, const Chain& chain) {
  HardWallOptions out = options;
  if (out.max_impacts == 0) out.max_impacts = default_impact_cap(chain);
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

namespace {

// The options a checkpoint keeps, for writing and reading alike (Io: CheckpointWriter or
// CheckpointReader).
template <class Io, class Options>
void transfer_options(Io& io, Options& o) {
  io.transfer(o.velocity);
  io.transfer(o.max_impacts);
  io.transfer(o.max_passes);
  io.transfer(o.precision);
  io.transfer(o.reference);
  io.transfer(o.engine);
  io.transfer(o.extended_modes);
  io.transfer(o.checkpoint_every);
}

// The soft wall's fields of the format's options block: zeta, velocity, max_impacts, max_passes
// (its defaults: soft_wall.hpp).
struct UnusedSoftFields {
  double zeta = 0.0, velocity = 1.0;
  std::uint64_t max_impacts = 0, max_passes = 0;
};
template <class Io, class Fields>
void transfer_unused(Io& io, Fields& f) {
  io.transfer(f.zeta);
  io.transfer(f.velocity);
  io.transfer(f.max_impacts);
  io.transfer(f.max_passes);
}

}  // namespace

void HardWallOptionsSection::save(CheckpointWriter& w) const {
  transfer_options(w, options_);
  const UnusedSoftFields unused;
  transfer_unused(w, unused);
}

HardWallOptions read_hard_wall_options(CheckpointReader& r, const LoadedCheckpoint& header) {
  HardWallOptions o;
  transfer_options(r, o);
  UnusedSoftFields unused;
  transfer_unused(r, unused);
  r.require_positive_finite(o.velocity, "the velocity");
  r.require_positive_finite(o.checkpoint_every, "checkpoint_every");
  // Written resolved (resolved() above): no automatic values left.
  r.require(o.max_impacts >= 1 && o.max_passes >= 1, "max_impacts or max_passes is 0");
  r.require(o.engine != HardWallEngine::automatic, "the engine is not resolved");
  r.require(o.engine != HardWallEngine::convolution ||
                (o.precision == Precision::standard && !o.reference),
            "the convolution engine runs in double precision on the fast search only");
  check_scaling(r, header, o.velocity);
  return o;
}

}  // namespace restitution::engine

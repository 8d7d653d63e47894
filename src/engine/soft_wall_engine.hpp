#pragma once
// The one-sided soft wall's engine behind soft_wall() and soft_wall_thermal() (soft_wall.hpp),
// and the options' section of its checkpoints. It fills the public solver's structs, so it
// includes soft_wall.hpp (tests/include_graph.py names the engine files that may).
#include <cstdint>

#include "engine/checkpoint_io.hpp"
#include "restitution/chain.hpp"
#include "restitution/observer.hpp"
#include "restitution/soft_wall.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::engine {

// The soft wall's name in a checkpoint's header.
inline constexpr char soft_wall_solver[] = "soft";

// soft_wall.hpp's check_wall_stiffness(): InputError("zeta") outside [1e-12 k_min, 1e12 k_max].
void check_wall_stiffness(const Chain& chain, double zeta);

// The paper's start (in contact at t = 0, every particle at -v_c) in the engine's units, fresh
// or resumed: `header` is what its checkpoints begin with (the options' section included);
// `resume`, when given, holds the state to continue from (right after the options' section).
// A checkpoint holds the state at the top of the loop (after a switch, before the search for
// the next): resuming there repeats nothing.
SoftWallResult soft_wall_engine(const Chain& chain, const Spectrum& free,
                                const SoftWallOptions& options, Observer* observer,
                                const CheckpointHeader& header, CheckpointReader* resume);

// A thermal start (thermal_draw.hpp): free, particle 1 outside the wall; no checkpoints.
SoftWallResult soft_wall_thermal_engine(const Chain& chain, const Spectrum& free, double zeta,
                                        double velocity, double temperature, std::uint64_t seed,
                                        Observer* observer);

// The options' section of a soft-wall checkpoint, after the header: the eight fields the format
// keeps for the hard wall's options first (one options block for both walls), at their
// defaults, then zeta, the velocity, max_impacts and max_passes (not the file names, nor
// checkpoint_every).
class SoftWallOptionsSection final : public CheckpointSection {
 public:
  explicit SoftWallOptionsSection(const SoftWallOptions& options) : options_(options) {}
  void save(CheckpointWriter& w) const override;

 private:
  const SoftWallOptions& options_;
};
// The section read back and checked against the header (zeta within the chain's range, the
// scaling): InputError("--resume") naming what is wrong.
SoftWallOptions read_soft_wall_options(CheckpointReader& r, const LoadedCheckpoint& header);

}  // namespace restitution::engine

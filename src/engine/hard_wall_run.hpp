#pragma once
// What every hard-wall engine shares, whichever runs (hard_wall_engines.hpp): the options with
// their automatic values resolved, the result's scalars from its impact lists, and the options'
// section of a checkpoint. It fills the public solver's structs, so it includes hard_wall.hpp
// (tests/include_graph.py names the engine files that may).
#include <cstddef>

#include "engine/checkpoint_io.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"

namespace restitution::engine {

// The hard wall's name in a checkpoint's header.
inline constexpr char hard_wall_solver[] = "hard";

// The options with their automatic values filled in for the chain.
HardWallOptions resolved(const HardWallOptions& options, const Chain& chain);

// The scalars of a result from its impact lists and the final state.
void finish(HardWallResult& result, const Chain& chain, double velocity, double energy_start,
            double energy_end, double internal_energy, double cm_velocity);

// The options' section of a hard-wall checkpoint, after the header: the resolved options (not
// the file names), then the four fields the format keeps for the soft wall's options (one
// options block for both walls: zeta, velocity, max_impacts, max_passes), at their defaults.
class HardWallOptionsSection final : public CheckpointSection {
 public:
  explicit HardWallOptionsSection(const HardWallOptions& options) : options_(options) {}
  void save(CheckpointWriter& w) const override;

 private:
  const HardWallOptions& options_;
};
// The section read back and checked against the header (resolved, the engine's constraints, the
// scaling): InputError("--resume") naming what is wrong.
HardWallOptions read_hard_wall_options(CheckpointReader& r, const LoadedCheckpoint& header);

}  // namespace restitution::engine

#pragma once
// The hard wall's record policy, one for the CLI (`--record`) and Python (`record=`): which
// recorders a request makes, their defaults (the modes followed, the trajectory's step) and what
// an engine or precision can record.
#include <cstddef>
#include <optional>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/observer.hpp"
#include "restitution/recorders.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::run {

// The modes followed when none are named: all for n <= 64, else the lowest 10 (0-based).
std::vector<std::size_t> default_modes(std::size_t n);

struct HardWallRecords {
  std::optional<ModeEnergyRecorder> mode_energies;  // per impact (not from the convolution engine)
  std::optional<FinalModeRecorder> final_modes;
  std::optional<TrajectoryRecorder> trajectory;
  // The recorders after `first` (a progress observer, or nullptr).
  ObserverList observers(Observer* first);
};

// Before the spectrum: InputError naming "record" or "precision" for a request the run cannot
// record (trajectory from the convolution engine or past max_normal_modes_size; modes or
// trajectory in extended precision).
void check_hard_wall_records(const Chain& chain, const HardWallOptions& options, bool modes,
                             bool trajectory);

// The recorders of a request: with `modes`, the mode energies of `followed` (0-based; empty: the
// default) at every impact and the final modes (the convolution engine: the final modes only);
// with `trajectory`, positions every `record_dt` (0: a twentieth of the fastest mode's period).
// InputError naming "record-dt" for a step the recorder refuses.
HardWallRecords hard_wall_records(const Chain& chain, const Spectrum& spectrum,
                                  const HardWallOptions& options, bool modes, bool trajectory,
                                  std::vector<std::size_t> followed, double record_dt);

}  // namespace restitution::run

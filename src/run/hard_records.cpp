#include "hard_records.hpp"

#include <numbers>
#include <string>

#include "restitution/errors.hpp"
#include "run_support.hpp"

namespace restitution::run {

std::vector<std::size_t> default_modes(std::size_t n) {
  std::vector<std::size_t> modes;
  for (std::size_t j = 0; j < (n > 64 ? 10 : n); ++j) modes.push_back(j);
  return modes;
}

ObserverList HardWallRecords::observers(Observer* first) {
  return ObserverList{first, mode_energies ? &*mode_energies : nullptr,
                      final_modes ? &*final_modes : nullptr, trajectory ? &*trajectory : nullptr};
}

void check_hard_wall_records(const Chain& chain, const HardWallOptions& options, bool modes,
                             bool trajectory) {
  if (options.precision == Precision::extended && (modes || trajectory))
    throw InputError("precision", "extended runs record impacts only (not modes or trajectory)");
  if (trajectory && chosen_engine(chain, options) == HardWallEngine::convolution)
    throw InputError("record", "trajectory needs the modes engine (--engine modes)");
  if (trajectory && chain.size() > max_normal_modes_size)
    throw InputError("record", "trajectory needs n <= " + std::to_string(max_normal_modes_size));
}

HardWallRecords hard_wall_records(const Chain& chain, const Spectrum& spectrum,
                                  const HardWallOptions& options, bool modes, bool trajectory,
                                  std::vector<std::size_t> followed, double record_dt) {
  HardWallRecords r;
  if (modes) {
    // The convolution engine has the modes at the end only.
    if (chosen_engine(chain, options) != HardWallEngine::convolution)
      r.mode_energies.emplace(followed.empty() ? default_modes(chain.size()) : followed);
    r.final_modes.emplace();
  }
  if (trajectory) {
    const double dt =
        record_dt > 0 ? record_dt : 2.0 * std::numbers::pi / spectrum.omega.back() / 20.0;
    record_dt_as_field([&] { return &r.trajectory.emplace(chain, dt); });
  }
  return r;
}

}  // namespace restitution::run

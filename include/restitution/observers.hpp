#pragma once
// Recorders: observers for run_hard_wall (hard_wall.hpp) that keep what the paper plots. Each
// is off unless constructed; a run without them (NullObserver) pays nothing.
//
//   ModeEnergyRecorder   E_j^(p) = |C_j^(p)|^2 / 2 for chosen modes after every impact p = 0..f
//                        (p = 0: before the first impact; Eq. 7; paper Figs. 4 and 10)
//   FinalModeRecorder    E_j^(f) against omega_j for every mode (paper Figs. 5 and 11)
//   TrajectoryRecorder   x_i(t) = (i-1) a + y_i(t) on a time grid (paper Figs. 2 and 8), from the
//                        full eigenvectors: y_i = Y + V tau + sum_j e_j[i] Re[C_j e^{-i w_j tau}] /
//                        (w_j sqrt(m_i))
//
// Mode indices are 0-based in code (0 = c.m. mode) and 1-based in files and on the CLI (the
// paper's j = 1 is the c.m. mode).
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "restitution/hard_wall.hpp"
#include "restitution/md.hpp"
#include "restitution/modal_state.hpp"
#include "restitution/spectrum.hpp"

namespace restitution {

class ModeEnergyRecorder : public NullObserver {
 public:
  explicit ModeEnergyRecorder(std::vector<std::size_t> modes);  // 0-based mode indices
  void on_start(const ModalState<double>& state);
  void on_impact(const ImpactEvent& event, const ModalState<double>& state);

  const std::vector<std::size_t>& modes() const noexcept { return modes_; }
  // energies()[p][k]: energy of mode modes()[k] after impact p (p = 0: before any), m a^2/t0^2.
  const std::vector<std::vector<double>>& energies() const noexcept { return rows_; }

 private:
  std::vector<std::size_t> modes_;
  std::vector<std::vector<double>> rows_;
  void record(const ModalState<double>& state);
};

class FinalModeRecorder : public NullObserver {
 public:
  void on_finish(const ModalState<double>& state, const HardWallResult& result);
  const std::vector<double>& energies() const noexcept { return energies_; }  // E_j^(f), all j
  const std::vector<double>& omega() const noexcept { return omega_; }

 private:
  std::vector<double> energies_, omega_;
};

// Positions on a time grid: times()[s] (t0), positions()[s][i] = x_i (a).
struct Trajectory {
  std::vector<double> times;
  std::vector<std::vector<double>> positions;
};

class TrajectoryRecorder : public NullObserver {
 public:
  // Samples at t = k dt (t0) during contact, then for a tail of max(tail_fraction T, 20 dt)
  // after the last impact. Throws InputError if the record would exceed max_values numbers.
  TrajectoryRecorder(const Chain& chain, double dt, double tail_fraction = 0.25,
                     std::size_t max_values = 20'000'000);
  void on_flight(const ModalState<double>& state, double t_begin, double t_end);

  const Trajectory& trajectory() const noexcept { return trajectory_; }

 private:
  NormalModes modes_;
  std::vector<double> inv_root_mass_, rest_position_;
  double dt_, tail_fraction_;
  std::size_t max_values_;
  std::size_t next_sample_ = 0;
  Trajectory trajectory_;
};

// MD positions every `every` steps (md.hpp), with the same size guard.
class MdTrajectoryRecorder : public MdObserver {
 public:
  explicit MdTrajectoryRecorder(std::size_t every, std::size_t max_values = 20'000'000)
      : every_(every), max_values_(max_values) {}
  std::size_t sample_every() const override { return every_; }
  void on_sample(double t, const std::vector<double>& x) override;
  const Trajectory& trajectory() const noexcept { return trajectory_; }

 private:
  std::size_t every_, max_values_;
  Trajectory trajectory_;
};

// Any subset of the recorders plus an optional per-impact callback (progress display).
struct RecorderSet {
  std::optional<ModeEnergyRecorder> mode_energies;
  std::optional<FinalModeRecorder> final_modes;
  std::optional<TrajectoryRecorder> trajectory;
  std::function<void(const ImpactEvent&)> on_each_impact;

  void on_start(const ModalState<double>& s) {
    if (mode_energies) mode_energies->on_start(s);
  }
  void on_impact(const ImpactEvent& e, const ModalState<double>& s) {
    if (mode_energies) mode_energies->on_impact(e, s);
    if (on_each_impact) on_each_impact(e);
  }
  void on_flight(const ModalState<double>& s, double t_begin, double t_end) {
    if (trajectory) trajectory->on_flight(s, t_begin, t_end);
  }
  void on_finish(const ModalState<double>& s, const HardWallResult& r) {
    if (final_modes) final_modes->on_finish(s, r);
  }
};

}  // namespace restitution

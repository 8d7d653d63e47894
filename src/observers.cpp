#include "restitution/observers.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "restitution/errors.hpp"

namespace restitution {

ModeEnergyRecorder::ModeEnergyRecorder(std::vector<std::size_t> modes) : modes_(std::move(modes)) {}

void ModeEnergyRecorder::record(const ModalState<double>& state) {
  std::vector<double> row;
  row.reserve(modes_.size());
  for (std::size_t j : modes_) row.push_back(j < state.size() ? state.mode_energy(j) : 0.0);
  rows_.push_back(std::move(row));
}

void ModeEnergyRecorder::on_start(const ModalState<double>& state) {
  record(state);
}

void ModeEnergyRecorder::on_impact(const ImpactEvent&, const ModalState<double>& state) {
  record(state);
}

void FinalModeRecorder::on_finish(const ModalState<double>& state, const HardWallResult&) {
  omega_ = state.omega();
  energies_.resize(state.size());
  for (std::size_t j = 0; j < state.size(); ++j) energies_[j] = state.mode_energy(j);
}

TrajectoryRecorder::TrajectoryRecorder(const Chain& chain, double dt, double tail_fraction,
                                       std::size_t max_values)
    : modes_(normal_modes(chain)), dt_(dt), tail_fraction_(tail_fraction), max_values_(max_values) {
  if (!std::isfinite(dt) || dt <= 0.0) throw InputError("record_dt", "must be positive and finite");
  const std::size_t n = chain.size();
  inv_root_mass_.resize(n);
  rest_position_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    inv_root_mass_[i] = 1.0 / std::sqrt(chain.masses[i]);
    rest_position_[i] = static_cast<double>(i) * chain.spacing;
  }
}

void TrajectoryRecorder::on_flight(const ModalState<double>& state, double t_begin, double t_end) {
  const std::size_t n = modes_.n;
  if (!std::isfinite(t_end)) t_end = t_begin + std::max(tail_fraction_ * t_begin, 20.0 * dt_);
  for (; static_cast<double>(next_sample_) * dt_ < t_end; ++next_sample_) {
    const double t = static_cast<double>(next_sample_) * dt_;
    if ((trajectory_.times.size() + 1) * n > max_values_) {
      throw InputError("record_dt", "the trajectory would hold more than " +
                                        std::to_string(max_values_) + " values; use a larger step");
    }
    const double tau = t - t_begin;
    // Mode coordinates alpha_j(tau) = Re[C_j e^{-i w_j tau}] / w_j, then y = M^-1/2 sum_j alpha_j
    // e_j.
    std::vector<double> alpha(n, 0.0);
    for (std::size_t j = 1; j < n; ++j) {
      const double w = state.omega()[j];
      alpha[j] =
          (state.amplitude_re(j) * std::cos(w * tau) + state.amplitude_im(j) * std::sin(w * tau)) /
          w;
    }
    std::vector<double> x(n);
    const double cm = state.cm_position() + state.cm_velocity() * tau;
    for (std::size_t i = 0; i < n; ++i) {
      double internal = 0.0;
      for (std::size_t j = 1; j < n; ++j) internal += modes_.component(i, j) * alpha[j];
      x[i] = rest_position_[i] + cm + internal * inv_root_mass_[i];
    }
    trajectory_.times.push_back(t);
    trajectory_.positions.push_back(std::move(x));
  }
}

void MdTrajectoryRecorder::on_sample(double t, const std::vector<double>& x) {
  if ((trajectory_.times.size() + 1) * x.size() > max_values_) {
    throw InputError("record_dt", "the trajectory would hold more than " +
                                      std::to_string(max_values_) + " values; use a larger step");
  }
  trajectory_.times.push_back(t);
  trajectory_.positions.push_back(x);
}

}  // namespace restitution

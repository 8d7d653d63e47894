#include "restitution/recorders.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "restitution/errors.hpp"

namespace restitution {

ModeEnergyRecorder::ModeEnergyRecorder(std::vector<std::size_t> modes) : modes_(std::move(modes)) {}

void ModeEnergyRecorder::record(const State& state) {
  std::vector<double> row;
  row.reserve(modes_.size());
  for (std::size_t j : modes_) row.push_back(j < state.size() ? state.mode_energy(j) : 0.0);
  rows_.push_back(std::move(row));
}

void ModeEnergyRecorder::on_start(const State& state) {
  record(state);
}

void ModeEnergyRecorder::on_impact(const ImpactEvent&, const State& state) {
  record(state);
}

void FinalModeRecorder::on_finish(const State& state) {
  const auto omega = state.omega();
  omega_.assign(omega.begin(), omega.end());
  energies_.resize(omega_.size());
  for (std::size_t j = 0; j < omega_.size(); ++j) energies_[j] = state.mode_energy(j);
}

TrajectoryRecorder::TrajectoryRecorder(const Chain& chain, double dt, double tail_fraction,
                                       std::size_t max_values)
    : chain_(chain), dt_(dt), tail_fraction_(tail_fraction), max_values_(max_values) {
  require_positive(dt, "record_dt");
  const std::size_t n = chain.size();
  inv_root_mass_.resize(n);
  rest_position_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    inv_root_mass_[i] = 1.0 / std::sqrt(chain.masses[i]);
    rest_position_[i] = static_cast<double>(i) * chain.spacing;
  }
}

void TrajectoryRecorder::reserve_one(std::size_t n) {
  if ((trajectory_.times.size() + 1) * n > max_values_) {
    throw InputError("record_dt", "the trajectory would hold more than " +
                                      std::to_string(max_values_) + " values; use a larger step");
  }
}

void TrajectoryRecorder::on_flight(const State& state, double t_begin, double t_end) {
  if (!modes_) modes_ = normal_modes(chain_);
  const std::size_t n = modes_->n;
  const auto omega = state.omega();
  if (!std::isfinite(t_end)) t_end = t_begin + std::max(tail_fraction_ * t_begin, 20.0 * dt_);
  for (; static_cast<double>(next_sample_) * dt_ < t_end; ++next_sample_) {
    const double t = static_cast<double>(next_sample_) * dt_;
    reserve_one(n);
    const double tau = t - t_begin;
    // Mode coordinates alpha_j(tau) = Re[C_j e^{-i w_j tau}] / w_j, then
    // y = M^-1/2 sum_j alpha_j e_j.
    std::vector<double> alpha(n, 0.0);
    for (std::size_t j = 1; j < n; ++j) {
      const double w = omega[j];
      const std::complex<double> c = state.amplitude(j);
      alpha[j] = (c.real() * std::cos(w * tau) + c.imag() * std::sin(w * tau)) / w;
    }
    std::vector<double> x(n);
    const double cm = state.cm_position() + state.cm_velocity() * tau;
    for (std::size_t i = 0; i < n; ++i) {
      double internal = 0.0;
      for (std::size_t j = 1; j < n; ++j) internal += modes_->component(i, j) * alpha[j];
      x[i] = rest_position_[i] + cm + internal * inv_root_mass_[i];
    }
    trajectory_.times.push_back(t);
    trajectory_.positions.push_back(std::move(x));
  }
}

void TrajectoryRecorder::on_sample(const State& state) {
  const auto x = state.positions();
  reserve_one(x.size());
  trajectory_.times.push_back(state.time());
  trajectory_.positions.emplace_back(x.begin(), x.end());
}

ObserverList::ObserverList(std::initializer_list<Observer*> observers) {
  for (Observer* o : observers) add(o);
}

void ObserverList::add(Observer* observer) {
  if (observer != nullptr) list_.push_back(observer);
}

void ObserverList::on_start(const State& s) {
  for (Observer* o : list_) o->on_start(s);
}
void ObserverList::on_impact(const ImpactEvent& e, const State& s) {
  for (Observer* o : list_) o->on_impact(e, s);
}
void ObserverList::on_flight(const State& s, double t_begin, double t_end) {
  for (Observer* o : list_) o->on_flight(s, t_begin, t_end);
}
double ObserverList::sample_interval() const {
  double interval = 0;
  for (const Observer* o : list_) {
    const double own = o->sample_interval();
    if (own > 0 && (interval == 0 || own < interval)) interval = own;
  }
  return interval;
}
// Every member that asks for samples gets them at the list's (smallest) interval.
void ObserverList::on_sample(const State& s) {
  for (Observer* o : list_) {
    if (o->sample_interval() > 0) o->on_sample(s);
  }
}
void ObserverList::on_finish(const State& s) {
  for (Observer* o : list_) o->on_finish(s);
}
bool ObserverList::keep_going(const State& s) {
  bool go = true;
  for (Observer* o : list_) go = o->keep_going(s) && go;
  return go;
}

}  // namespace restitution

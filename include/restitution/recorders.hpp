#pragma once
// Recorders: observers (observer.hpp) that keep what the paper plots. Each is off unless
// constructed and passed to a run.
//
//   ModeEnergyRecorder   E_j^(p) = |C_j^(p)|^2 / 2 for chosen modes after every impact p = 0..f
//                        (p = 0: before the first impact; Eq. 7; paper Figs. 4 and 10)
//   FinalModeRecorder    E_j^(f) against omega_j for every mode (paper Figs. 5 and 11)
//   TrajectoryRecorder   x_i(t) = (i-1) a + y_i(t) on a time grid (paper Figs. 2 and 8). From a
//                        normal-mode solver's flights, with the full eigenvectors:
//                          y_i = Y + V tau + sum_j e_j[i] Re[C_j e^{-i w_j tau}] / (w_j sqrt(m_i));
//                        from MD's samples as they come.
//   ObserverList         several observers as one; ImpactCallback: a function per impact
//
// Mode indices are 0-based in code (0 = c.m. mode) and 1-based in files and on the CLI (the
// paper's j = 1 is the c.m. mode).
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/observer.hpp"
#include "restitution/spectrum.hpp"

namespace restitution {

class ModeEnergyRecorder : public Observer {
 public:
  explicit ModeEnergyRecorder(std::vector<std::size_t> modes);  // 0-based mode indices
  void on_start(const State& state) override;
  void on_impact(const ImpactEvent& event, const State& state) override;

  const std::vector<std::size_t>& modes() const noexcept { return modes_; }
  // energies()[p][k]: energy of mode modes()[k] after impact p (p = 0: before any), m a^2/t0^2.
  const std::vector<std::vector<double>>& energies() const noexcept { return rows_; }

 private:
  std::vector<std::size_t> modes_;
  std::vector<std::vector<double>> rows_;
  void record(const State& state);
};

class FinalModeRecorder : public Observer {
 public:
  void on_finish(const State& state) override;
  const std::vector<double>& energies() const noexcept { return energies_; }  // E_j^(f), all j
  const std::vector<double>& omega() const noexcept { return omega_; }        // omega_j (1/t0)

 private:
  std::vector<double> energies_, omega_;
};

// Positions on a time grid: times()[s] (t0), positions()[s][i] = x_i (a).
struct Trajectory {
  std::vector<double> times;
  std::vector<std::vector<double>> positions;
};

class TrajectoryRecorder : public Observer {
 public:
  // Samples every dt (t0): from a normal-mode solver at t = k dt during contact, then for a tail
  // of max(tail_fraction T, 20 dt) after the last impact (the eigenvectors, O(n^2) memory, are
  // computed at the first flight: n <= max_normal_modes_size); from MD every
  // max(1, round(dt / step)) steps. Throws InputError("record_dt") if dt is not positive, or if
  // the record would exceed max_values numbers.
  TrajectoryRecorder(const Chain& chain, double dt, double tail_fraction = 0.25,
                     std::size_t max_values = 20'000'000);
  void on_flight(const State& state, double t_begin, double t_end) override;
  double sample_interval() const override { return dt_; }
  void on_sample(const State& state) override;

  const Trajectory& trajectory() const noexcept { return trajectory_; }

 private:
  Chain chain_;
  std::optional<NormalModes> modes_;
  std::vector<double> inv_root_mass_, rest_position_;
  double dt_, tail_fraction_;
  std::size_t max_values_;
  std::size_t next_sample_ = 0;
  Trajectory trajectory_;
  void reserve_one(std::size_t n);
};

// Calls a function at every impact (a progress line, a counter).
class ImpactCallback : public Observer {
 public:
  explicit ImpactCallback(std::function<void(const ImpactEvent&)> f) : f_(std::move(f)) {}
  void on_impact(const ImpactEvent& event, const State&) override { f_(event); }

 private:
  std::function<void(const ImpactEvent&)> f_;
};

// Several observers as one, called in the order they were added (null entries skipped).
class ObserverList : public Observer {
 public:
  ObserverList() = default;
  ObserverList(std::initializer_list<Observer*> observers);
  void add(Observer* observer);
  bool empty() const noexcept { return list_.empty(); }

  void on_start(const State& s) override;
  void on_impact(const ImpactEvent& e, const State& s) override;
  void on_flight(const State& s, double t_begin, double t_end) override;
  double sample_interval() const override;  // the smallest positive one
  void on_sample(const State& s) override;
  void on_finish(const State& s) override;
  bool keep_going(const State& s) override;  // every member asked; false if any says stop

 private:
  std::vector<Observer*> list_;
};

}  // namespace restitution

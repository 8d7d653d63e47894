#pragma once
// Units for extreme inputs. eta does not depend on the scale of the springs, of the masses or of
// the approach speed (the equations and the wall are linear and scale invariant), but the
// engine's intermediate quantities do: omega_j^8 in the models' bounds, M v^2 in the energy.
// Outside a comfortable window the solvers run on a copy in other units, k' = 2^a k (and zeta),
// m' = 2^b m, v' = 2^c v with a, b even, so that every conversion is a power of two and exact:
//
//   times t = t' 2^((a-b)/2),  speeds v = v' 2^-c,  lengths x = x' 2^((a-b)/2 - c)
//
// and the results are converted back. Inside the window (every k, m, zeta, v in
// [2^-40, 2^40]) nothing is scaled, so ordinary runs are untouched.
#include <complex>
#include <span>
#include <string>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/observer.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::engine {

struct Scaling {
  int spring_exp = 0;    // a: k' = 2^a k (zeta likewise); even
  int mass_exp = 0;      // b: m' = 2^b m; even
  int velocity_exp = 0;  // c: v' = 2^c v

  bool identity() const noexcept { return spring_exp == 0 && mass_exp == 0 && velocity_exp == 0; }
  // Factors from the scaled run's units back to the caller's: x = x' * factor.
  double time() const noexcept;       // 2^((a-b)/2)
  double frequency() const noexcept;  // 1 / time()
  double speed() const noexcept;      // 2^-c
  double length() const noexcept;     // speed() * time()
  double mass() const noexcept;       // 2^-b
  double energy() const noexcept;     // mass() * speed()^2
};

// The scaling for a chain, approach speed and wall stiffness (0: none). Throws InputError when
// the chain's own spread (k_max / k_min, m_max / m_min) or the wall's ratio to the springs is
// beyond what any scaling can bring into range.
Scaling scaling_for(const Chain& chain, double velocity, double zeta = 0.0);

// For the solvers that run in the units given (thermal states, two chains, nonlinear bonds):
// throws InputError unless every k, m, zeta (0: none) and the speed lie in the window where
// nothing is scaled, naming the first quantity outside it ("springs", "masses", "zeta" or
// `velocity_field`, each after `prefix`), so that a refusal names what the caller gave, not a
// quantity derived from it. `what` begins the message ("thermal runs").
void require_unscaled(const Chain& chain, double velocity, double zeta, const std::string& what,
                      const std::string& velocity_field = "velocity",
                      const std::string& prefix = "");

// The chain, spectrum and speed in the scaled units.
Chain scaled(const Chain& chain, const Scaling& s);
Spectrum scaled(const Spectrum& spectrum, const Scaling& s);  // omega' = omega / frequency()

// What an observer of the caller's sees of a scaled run: every quantity in the caller's units.
class ScaledObserver : public Observer {
 public:
  ScaledObserver(Observer* inner, const Scaling& s, std::span<const double> omega)
      : inner_(inner), s_(s), omega_(omega) {}
  void on_start(const State& state) override;
  void on_impact(const ImpactEvent& event, const State& state) override;
  void on_flight(const State& state, double t_begin, double t_end) override;
  double sample_interval() const override;
  void on_sample(const State& state) override;
  void on_finish(const State& state) override;
  bool keep_going(const State& state) override;

 private:
  class View;
  Observer* inner_;
  Scaling s_;
  std::span<const double> omega_;  // the caller's frequencies (the scaled ones are omega_ / f)
  mutable std::vector<double> positions_, velocities_;
};

}  // namespace restitution::engine

#pragma once
// The kernel of collide() (collide.hpp): one chain's free motion in normal modes, seen from its
// contact particle, and the search for the first root of the gap between two of them.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::engine {

// A chain between contacts: c.m. Y, V and amplitudes C_j at the reference time (the last
// contact), mass weighted as in modal_state.hpp; the contact particle's displacement is
// u_c(tau) = Y + V tau + sum_j h_j Re[C_j e^{-i omega_j tau}] / omega_j, h_j = g_j / sqrt(m_c).
class ContactModes {
 public:
  // `spectrum` is the chain's as seen from its contact particle (g_j its components); the chain
  // starts unstrained at velocity v.
  ContactModes(const Chain& chain, const Spectrum& spectrum, double velocity);

  // The particle's displacement and its first three derivatives tau after the reference.
  void add_jet(long double tau, double sign, long double (&jet)[4]) const;
  // sum_j |h_j| |C_j| omega_j^(k-1) for k = 0..3: |d^k/dtau^k| of the mode part is at most this.
  void add_bounds(double (&b)[4]) const;
  // Moves the reference by tau and gives the contact particle the impulse dp (Eq. 11's form).
  void kick(long double tau, long double dp);
  // sqrt(2 E_int C / m_c): how far the free chain's contact particle can be from Y + V tau.
  double reach() const;
  // The thermal state (thermal_draw.hpp): Re C_j, Im C_j ~ N(0, T), and the approach's phase.
  void thermalize(double temperature, std::uint64_t seed);
  double phase() const { return phase_; }  // u in [0, 1) of the last thermalize()
  // sum_j |h_j| |C_j| / omega_j: the contact particle never strays further from Y + V tau.
  double excursion_bound() const;
  // Shifts the chain by dy (the c.m. and every particle).
  void shift(long double dy) { y_ += dy; }

  long double cm_position() const { return y_; }
  long double cm_velocity() const { return v_; }
  double total_mass() const { return static_cast<double>(mass_); }
  double contact_mass() const { return m_c_; }
  double internal_energy() const;
  double total_energy() const;
  std::size_t size() const { return omega_.size() + 1; }
  const std::vector<double>& omega() const { return omega_; }
  std::vector<double> mode_energies() const;  // j = 0: M V^2 / 2

 private:
  std::vector<double> omega_, h_;  // internal modes only
  std::vector<long double> re_, im_;
  long double y_ = 0, v_ = 0, mass_ = 0;
  double m_c_ = 1, compliance_ = 0, phase_ = 0;
};

enum class ContactOutcome { contact, receded, horizon };
struct Contact {
  ContactOutcome outcome = ContactOutcome::horizon;
  long double tau = 0;  // when (after the reference)
  double speed = 0;     // closing speed -s'(tau)
  std::size_t evaluations = 0, grazes = 0;
};

// The first s > 0 where p(s) = g0 + g1 s + g2 s^2 / 2 - b3 s^3 / 6 vanishes (two_chains.cpp).
double safe_step(double g0, double g1, double g2, double b3);

inline constexpr std::size_t max_steps_per_flight = 10'000'000;

// The first root of a gap s(tau) >= 0 with s'(tau) < 0, tau > 0. `jet(tau, out)` adds s and its
// first three derivatives to out; bound[k] bounds the k-th derivative of its oscillating part
// (the rest is linear in tau: sizes y_size + v_size tau, its rounding scale). Each step goes to
// the first root of the jet's cubic lower bound (safe_step), or of the second-order one
// s0 + s1 d - b2 d^2 / 2 where that is further, so no root is passed. A value within rounding
// of 0 with s' < 0 is the contact; with s' >= 0 a graze (no impulse), stepped over. Past tau_end
// (the caller's proof that s > 0 from there on) the gap never closes.
template <class Jet>
Contact next_contact(Jet&& jet, const double (&bound)[4], double y_size, double v_size,
                     double tau_end) {
  Contact c;
  if (tau_end < 0.0) {
    c.outcome = ContactOutcome::receded;
    return c;
  }
  long double t = 0;
  for (std::size_t step = 0; step < max_steps_per_flight; ++step) {
    long double j[4] = {0, 0, 0, 0};
    jet(t, j);
    ++c.evaluations;
    const double g0 = static_cast<double>(j[0]), g1 = static_cast<double>(j[1]);
    const double scale = bound[0] + y_size + v_size * static_cast<double>(t);
    const double tol = 64.0 * std::numeric_limits<double>::epsilon() * scale;
    if (g0 <= tol) {
      if (g1 < 0.0 && (t > 0 || g0 < 0.0)) {
        c.outcome = ContactOutcome::contact;
        c.tau = t;
        c.speed = -g1;
        return c;
      }
      if (t > 0) ++c.grazes;
    }
    double s = safe_step(g0 <= tol ? 0.0 : g0, g0 <= tol ? std::max(g1, tol) : g1,
                         static_cast<double>(j[2]), bound[3]);
    if (g0 > tol && bound[2] > 0.0) {
      // The root of g0 + g1 d - b2 d^2 / 2 in the form without cancellation for either sign.
      const double root = std::sqrt(g1 * g1 + 2.0 * bound[2] * g0);
      s = std::max(s, g1 >= 0.0 ? (g1 + root) / bound[2] : 2.0 * g0 / (root - g1));
    }
    t += s;
    if (static_cast<double>(t) > tau_end) {
      c.outcome = ContactOutcome::receded;
      return c;
    }
  }
  return c;
}

}  // namespace restitution::engine

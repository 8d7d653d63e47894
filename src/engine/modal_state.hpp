#pragma once
// The chain between wall impacts, in normal-mode form (paper Eqs. 5-6 and 9):
//
//   y(t) = Y + V (t - t_p)                                         (c.m. mode, omega_1 -> 0+)
//        + M^{-1/2} sum_{j>=2} e_j Re[C_j e^{-i omega_j (t - t_p)}] / omega_j
//
// Y, V are the c.m. displacement and velocity: the limit omega_1 -> 0 of Eq. 6 is
// alpha_1 = A_1 + B_1 t, kept explicitly, never a division by a tiny omega.
// C_j = omega_j alpha_j + i alpha_j' are the mass-weighted amplitudes at the reference time t_p
// (the last impact), so the energy in mode j is E_j = |C_j|^2 / 2 (Eq. 7; equal masses m:
// (m/2)|C_j|^2 in the paper's normalisation) and E_1 = M V^2 / 2. Particle 1's coordinate y_1
// needs only g_j = e_j[1] (mode_sums.hpp).
//
// The fast path (on by default). Between impacts of a plateau (paper Sec. III: dt_p ~ lambda)
// the next return is near the last interval tau_B. The state keeps "anchor" phases
// e^{-i omega_j tau_B}; the impulse at tau_B + delta then needs no sin/cos, and the same pass
// (fast_pass.hpp) yields Taylor models of y_1 of degree K = 8 about the impact (tau = 0: no
// phases needed; it serves [0, tau_B / 2]) and about tau_B (the rest), with the remainder bound
//
//   B_{K+1} r^{K+1} / (K+1)!,   B_{K+1} = sum_j h_j |C_j| omega_j^K.
//
// The search (first_return.hpp) runs on the models, their remainders in the jets' err_k, so a
// plateau impact costs one pass over the modes. Where a model does not reach (first and last
// impacts, irregular chains), jets fall back to real passes, and a new anchor is taken at the new
// interval. Models serve an "accurate" jet only where their remainder is below rounding.
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "engine/checkpoint_io.hpp"
#include "engine/fast_pass.hpp"
#include "engine/first_return.hpp"
#include "engine/head.hpp"
#include "engine/mode_sums.hpp"
#include "restitution/chain.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::engine {

// The head's size chosen by the state itself (default_extended_modes below): the value of
// HardWallOptions::extended_modes' automatic_extended_modes, so that the options pass through
// unchanged (modes_engine.cpp, which sees both, asserts that they agree).
inline constexpr std::size_t automatic_head = static_cast<std::size_t>(-1);

template <class Real>
class ModalState {
 public:
  // The paper's initial state (Sec. II): unstrained, every particle moving at -velocity, particle
  // 1 at x = 0 (so the first impact is at t = 0 with speed `velocity`). The c.m. and the lowest
  // `extended_modes` internal modes are carried in long double (see below).
  ModalState(const Chain& chain, const Spectrum& spectrum, double velocity,
             std::size_t extended_modes = automatic_head, bool fast_path = true);

  // y_1 and derivatives tau after the reference time: a Taylor model where one reaches (fast
  // path), else one pass. `accurate`: as good as scalar sin/cos, with phases kept for the next
  // impact; otherwise a fast vectorised pass or a looser model.
  Jet<Real> jet(Real tau, bool accurate = false);

  // Advances the reference time by tau and applies the wall's impulse at speed v (Eq. 11):
  // C_j <- C_j e^{-i omega_j tau} + 2 i sqrt(m_1) g_j v, Y <- Y + V tau, V <- V + 2 m_1 v / M.
  Flight<Real> impact(Real tau, Real speed);

  // Everything the state holds, for a checkpoint; load() restores it into a state constructed
  // for the same chain, spectrum and options, which then continues bit for bit.
  void save(CheckpointWriter& w) const;
  void load(CheckpointReader& r);

  std::size_t passes() const noexcept { return passes_; }  // passes over all modes so far
  std::size_t size() const noexcept { return omega_->size(); }
  // omega_j, j = 0 is c.m.: the spectrum's own (it must outlive the state, as in run_hard_wall).
  const std::vector<double>& omega() const noexcept { return *omega_; }
  double cm_position() const noexcept { return static_cast<double>(cm_position_); }  // Y (a)
  double cm_velocity() const noexcept { return static_cast<double>(cm_velocity_); }  // V (a/t0)
  double total_mass() const noexcept { return static_cast<double>(total_mass_); }
  // C_j at the reference time for j >= 1 (0-based; j = 0 is the c.m. mode, C = 0 there).
  double amplitude_re(std::size_t j) const noexcept;
  double amplitude_im(std::size_t j) const noexcept;
  double mode_energy(std::size_t j) const noexcept;  // E_j, 0-based; j = 0: M V^2 / 2
  double internal_energy() const noexcept;           // sum_{j>=1} E_j
  double total_energy() const noexcept;

  // Why long double for the head: during contact the c.m. displacement Y and the lowest modes'
  // terms in y_1 are O(n) (the chain is compressed by ~n/2 a) while y_1 itself is ~0 at an
  // impact, so their rounding (eps n per impact) is what limits eta. Carrying them in long
  // double (and the rest in double) removes that term; the tail modes' terms decay like 1/j^2.
  // The head grows with n, as the cancellation it removes does: none below n = 256, then n / 128
  // modes (at least 8, at most 2048), in whole SIMD vectors (the constructor rounds any head up
  // to a multiple of 8, so the tail's pass starts on a vector boundary, which matters for its
  // speed). The tail's largest terms, ~n / head^2 each and n / head in all, then stay the same
  // size as n grows: what is left of them, summed in double, recurs impact after impact on a
  // plateau (the head sizes measured against the converged eta: docs/accuracy.md). The fast
  // path's impulse on the head runs in SIMD double-double where the CPU has FMA (head.hpp).
  static std::size_t default_extended_modes(std::size_t n) {
    return n < 256 ? 0 : std::min<std::size_t>(2048, std::max<std::size_t>(8, n / 128));
  }

 private:
  // The one field list behind save() and load() (Io: CheckpointWriter or CheckpointReader).
  template <class Io, class Self>
  static void transfer(Io& io, Self& self);
  using Wide = long double;
  struct Model {  // y_1(center + d) = sum_k coeff[k] d^k / k! + remainder
    Wide center = 0;
    std::array<Wide, model_order + 1> coeff{};
    std::array<Real, model_order + 1> fast{};  // coeff rounded to Real (search steps)
  };

  const std::vector<double>* omega_;
  ModeArrays<Real> modes_;  // every internal mode: fast passes, and the tail
  Amplitudes<Real> amp_;    // every internal amplitude; the head entries mirror head_.amp
  Phases<Real> phases_;     // tail phases from the last accurate pass; tau = NaN when stale
  Wide cm_position_ = 0, cm_velocity_ = 0;
  Wide total_mass_ = 0, first_mass_ = 0;
  std::array<Wide, 4> bound_{};  // B_0..B_3 of the current amplitudes (mode_sums.hpp)
  std::size_t passes_ = 0;

  // The head: internal modes [0, size) carried in Wide (the why: above).
  struct Head {
    std::size_t size = 0;
    ModeArrays<Wide> modes;
    mutable Amplitudes<Wide> amp;
    Phases<Wide> phases;
    Anchor<Wide> anchor;  // only where the CPU lacks FMA (else the double anchor serves)
    // In double-double for the fast path's impulse (kick_head_dd, where the CPU has FMA): its
    // amplitudes are the master copy while dd_valid, `amp` their long-double rounding, refreshed
    // only when read (sync_head: amp_stale says it is behind), not at every impact (the x87
    // conversions are slow).
    DoubleDoubleHead dd;
    bool dd_valid = true;
    mutable bool amp_stale = false;
  } head_;

  // The fast path: anchor phases and the Taylor models of the current flight.
  struct FastPath {
    bool on = true;
    bool anchored = false;  // anchor phases valid for tau_B
    Anchor<Real> anchor;    // the tail's (and the head's, where the CPU has FMA)
    bool models = false;    // the models describe the current flight
    Model model_0, model_b;
    bool model_0_full = false;  // model 0's k >= 4 summed (else only k < 4: complete_model_0)
    bool model_0_used = false;  // a search step of this flight used model 0
    Wide top_bound = 0;         // B_{K+1} of the current amplitudes
    std::array<Wide, 2> tail_bound{};  // B_0, B_1 of the double tail alone (its rounding scale)
    // Model B is as accurate as a pass within r <= reach_limit where r^(K+1) <= reach_pow[0]
    // and r^K <= reach_pow[1] (within_reach).
    Wide reach_limit = 0;
    std::array<Wide, 2> reach_pow{};
  } fast_;

  Jet<Real> make_jet(const std::array<Wide, 4>& sums, Wide tau) const;
  // chose_0: model 0 was the one to use (false is then returned if its k >= 4 are missing).
  bool model_jet(Real tau, bool accurate, Jet<Real>& out, bool& chose_0) const;
  bool search_jet(const Model& m, Real d, Real t, Jet<Real>& out) const;
  Real remainders(Real r, Real t, Jet<Real>& out) const;
  void complete_model_0();
  bool within_reach(Wide r) const;
  static void round_model(Model& m);
  void take_anchor(Real tau_b);
  Flight<Real> finish_impact(Real tau, Real speed, const std::array<Wide, 4>& sums);
  void mirror_head();
  void sync_head() const;
};

extern template class ModalState<double>;
extern template class ModalState<long double>;

}  // namespace restitution::engine

#pragma once
// The words every part of restitution shares: what happened (ImpactEvent), why a run stopped
// (StopReason), and the choices a run is made of (wall, integrator, impact rule, spectrum
// solver, precision, engine, soft-wall model). Each enum has one name table (EnumNames below),
// which the JSON writer, the CLI's parsers and help, the Python module and the error messages
// all read: a name is spelled in one place.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "restitution/errors.hpp"

namespace restitution {

// One wall impact of particle 1 (hard wall), or the start of one contact phase (soft wall, MD).
struct ImpactEvent {
  std::size_t p;  // impact number, 1-based
  double time;    // t_p (t0)
  double speed;   // v_p = -xdot_1(t_p^-) (a/t0)
};

enum class StopReason {
  receded,      // proved: the chain recedes and no further impact is possible
  max_impacts,  // hit the impact cap; eta is not final
  horizon,      // a search or a time limit ran out without a proof either way; eta is not final
  duration,     // ran the requested time (MD in the harmonic well)
  half_period,  // exact harmonic well: half a period of its lowest mode (paper Sec. V)
  unstable,     // MD: the state became non-finite or the energy drifted beyond 100 %; not final
  interrupted,  // stopped on request (a signal, KeyboardInterrupt); not final
  quiet,        // MD, nonlinear bonds without a proof (a bond that can break): no contact for
                // max(2 n sqrt(m_max / k_min), the contact so far) while receding; a criterion
};
// Whether a run that stopped for this reason has its final answer.
constexpr bool is_final(StopReason reason) noexcept {
  return reason == StopReason::receded || reason == StopReason::duration ||
         reason == StopReason::half_period || reason == StopReason::quiet;
}

enum class WallKind {
  hard,  // x_1 = 0 reflects (paper Eqs. 8-13)
  soft,  // one-sided: force -zeta x_1 while x_1 < 0
  well,  // harmonic well zeta x_1^2 / 2 on both sides (paper Sec. V)
};
enum class Integrator {
  euler_cromer,     // symplectic Euler, order 1 (the paper's)
  velocity_verlet,  // order 2
  yoshida4,         // Yoshida's (Forest-Ruth's) composition of three Verlet steps, order 4
};
// MD's force law between neighbours (conventions.md, "Beyond the paper"); r the bond's stretch.
enum class BondKind {
  harmonic,       // k r^2 / 2
  fpu_alpha,      // k r^2 / 2 + alpha r^3 / 3
  fpu_beta,       // k r^2 / 2 + beta r^4 / 4
  toda,           // (a / b) e^{-b r} + a r, k = a b
  lennard_jones,  // 4 eps [(s / (a + r))^12 - (s / (a + r))^6], s = 2^(-1/6) a, k = 72 eps / a^2
  hertz,          // contact only: force k_H (-r)^(3/2) for r < 0
};
enum class ImpactRule {
  automatic,  // step_end for Euler-Cromer (the paper's rule), located for velocity Verlet
  located,    // cut the step where the integrator's own x_1 reaches 0
  step_end,   // hard: reflect x_1 and v_1 at the end of the step; soft: no cut
};
enum class SpectrumSolver {
  automatic,    // closed form for homogeneous chains, general otherwise
  closed_form,  // homogeneous chains only
  general,      // any chain: Laguerre on pivot sweeps (spectrum.hpp)
  lapack,       // any chain: LAPACK dqds + dlar1v, the slower O(n^2) cross-check
};
enum class Precision {
  standard,  // double, with the long-double head (hard_wall.hpp)
  extended,  // the whole mapping in long double: a check of the double result's digits
};
enum class HardWallEngine {
  automatic,    // the faster engine for the chain (hard_wall.hpp: convolution from the crossover)
  modes,        // event-driven normal modes, O(n) per impact (paper Eqs. 8-13)
  convolution,  // particle 1's causal convolution on FFTs, O(n log^2 n) per run
};
enum class SoftModel {
  one_sided,  // the physical wall: force -zeta x_1 while x_1 < 0
  well,       // the paper's model: H_I = zeta x_1^2 / 2 on both sides
};

// The name table of each enum: every value with its one spelling.
template <class E>
struct EnumNames;
template <>
struct EnumNames<StopReason> {
  static constexpr std::array<std::pair<StopReason, const char*>, 8> table{
      {{StopReason::receded, "receded"},
       {StopReason::max_impacts, "max_impacts"},
       {StopReason::horizon, "horizon"},
       {StopReason::duration, "duration"},
       {StopReason::half_period, "half_period"},
       {StopReason::unstable, "unstable"},
       {StopReason::interrupted, "interrupted"},
       {StopReason::quiet, "quiet"}}};
};
template <>
struct EnumNames<WallKind> {
  static constexpr std::array<std::pair<WallKind, const char*>, 3> table{
      {{WallKind::hard, "hard"}, {WallKind::soft, "soft"}, {WallKind::well, "well"}}};
};
template <>
struct EnumNames<Integrator> {
  static constexpr std::array<std::pair<Integrator, const char*>, 3> table{
      {{Integrator::euler_cromer, "euler-cromer"},
       {Integrator::velocity_verlet, "velocity-verlet"},
       {Integrator::yoshida4, "yoshida4"}}};
};
template <>
struct EnumNames<BondKind> {
  static constexpr std::array<std::pair<BondKind, const char*>, 6> table{
      {{BondKind::harmonic, "harmonic"},
       {BondKind::fpu_alpha, "fpu-alpha"},
       {BondKind::fpu_beta, "fpu-beta"},
       {BondKind::toda, "toda"},
       {BondKind::lennard_jones, "lennard-jones"},
       {BondKind::hertz, "hertz"}}};
};
template <>
struct EnumNames<ImpactRule> {
  static constexpr std::array<std::pair<ImpactRule, const char*>, 3> table{
      {{ImpactRule::automatic, "auto"},
       {ImpactRule::located, "located"},
       {ImpactRule::step_end, "step-end"}}};
};
template <>
struct EnumNames<SpectrumSolver> {
  static constexpr std::array<std::pair<SpectrumSolver, const char*>, 4> table{
      {{SpectrumSolver::automatic, "auto"},
       {SpectrumSolver::closed_form, "closed-form"},
       {SpectrumSolver::general, "general"},
       {SpectrumSolver::lapack, "lapack"}}};
};
template <>
struct EnumNames<Precision> {
  static constexpr std::array<std::pair<Precision, const char*>, 2> table{
      {{Precision::standard, "double"}, {Precision::extended, "extended"}}};
};
template <>
struct EnumNames<HardWallEngine> {
  static constexpr std::array<std::pair<HardWallEngine, const char*>, 3> table{
      {{HardWallEngine::automatic, "auto"},
       {HardWallEngine::modes, "modes"},
       {HardWallEngine::convolution, "convolution"}}};
};
template <>
struct EnumNames<SoftModel> {
  static constexpr std::array<std::pair<SoftModel, const char*>, 2> table{
      {{SoftModel::one_sided, "one-sided"}, {SoftModel::well, "well"}}};
};

template <class E>
concept NamedEnum = requires {
  EnumNames<E>::table;
};

template <NamedEnum E>
constexpr const char* to_string(E value) noexcept {
  for (const auto& [v, name] : EnumNames<E>::table) {
    if (v == value) return name;
  }
  return "unknown";
}

// Every spelling, in table order (CLI choices, messages).
template <NamedEnum E>
std::vector<std::string> enum_names() {
  std::vector<std::string> out;
  for (const auto& entry : EnumNames<E>::table) out.emplace_back(entry.second);
  return out;
}

// The value spelled `text`; InputError naming `field` and the choices otherwise.
template <NamedEnum E>
E from_string(std::string_view text, const std::string& field) {
  std::string choices;
  for (const auto& [v, name] : EnumNames<E>::table) {
    if (text == name) return v;
    if (!choices.empty()) choices += ", ";
    choices += name;
  }
  throw InputError(field, "must be one of " + choices + "; got '" + std::string(text) + "'");
}

}  // namespace restitution

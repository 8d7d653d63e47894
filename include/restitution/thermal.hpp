#pragma once
// Thermal initial states (conventions.md, "Beyond the paper"): the c.m. moves at -v_c, every
// internal mode is drawn from the canonical ensemble at temperature T (k_B = 1, T in m v_c^2):
// Re C_j, Im C_j ~ N(0, T) in mass-weighted amplitudes, so <E_j> = T. The chain starts at the
// distance D + U from the wall, D = sum_j |g_j| |C_j| / (sqrt(m_1) omega_j) (particle 1 never
// strays further from the c.m. line) and U = v_c u, u uniform on one period of the lowest mode,
// so the first impact comes at a random phase; t = 0 is that impact. eta and e as for the cold
// chain (c.m. after over before); they can exceed 1. Draws are deterministic per seed.
//
// The runs are exact and event-driven on the two-chain kernel (engine/two_chains.hpp: the
// provably first root of the gap by jet lower bounds, the end from the chain's reach bound);
// at T = 0 it is the cold experiment, which tests check against the normal-mode engine.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/observer.hpp"
#include "restitution/spectrum.hpp"

namespace restitution {

// One thermal hard-wall run. Throws InputError for a bad chain, speed or temperature.
HardWallResult hard_wall_thermal(const Chain& chain, const Spectrum& spectrum, double velocity,
                                 double temperature, std::uint64_t seed,
                                 Observer* observer = nullptr);

// The most draws one call of the CLI (--samples) or of Python's thermal_samples() takes: every
// draw is kept in memory until the summary, and a mistyped count (10^12) should be refused at
// once rather than run for days.
inline constexpr std::size_t max_thermal_samples = 1'000'000;

// What N draws (seeds S .. S + N - 1) give.
struct ThermalSummary {
  std::size_t samples = 0;
  double eta_mean = 0, eta_std = 0;       // std: the sample standard deviation (N - 1)
  std::array<double, 5> eta_quantiles{};  // 5, 25, 50, 75, 95 %
  double velocity_ratio_mean = 0;         // <e>
  double p_eta_above_1 = 0;               // fraction of draws with eta > 1
  double tasaki_ratio = 0;                // max (e - 1) / sqrt(T / (M v_c^2)), M the (reduced) mass
};
// eta and e of each draw; `mass` M (a chain on a wall: its mass; two chains: M_A M_B / (M_A +
// M_B)), `velocity` v_c (two chains: v_A + v_B).
ThermalSummary summarize_thermal(const std::vector<double>& eta, const std::vector<double>& e,
                                 double temperature, double mass, double velocity);

}  // namespace restitution

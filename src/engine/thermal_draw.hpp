#pragma once
// The draws of a thermal initial state (thermal.hpp): Re C_j, Im C_j ~ N(0, T) for each internal
// mode (mass weighted, C_j = omega_j alpha_j + i alpha_j'), and the random phase u in [0, 1) of
// the approach. std::mt19937_64 is specified bit for bit by the standard; the normals come from
// our own Box-Muller rather than std::normal_distribution, whose algorithm is the library's, so
// a seed gives the same chain on every machine.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace restitution::engine {

struct ThermalDraw {
  std::vector<double> re, im;  // C_j of the internal modes, lowest first
  double phase = 0;            // u: the approach starts u periods of the lowest mode away
};

inline ThermalDraw draw_thermal(std::size_t internal_modes, double temperature,
                                std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double sigma = std::sqrt(temperature);
  const auto normal = [&] {  // Box-Muller on two 53-bit uniforms, u1 in (0, 1]
    const double u1 = (static_cast<double>(rng() >> 11) + 1.0) * 0x1p-53;
    const double u2 = static_cast<double>(rng() >> 11) * 0x1p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  };
  ThermalDraw d;
  d.re.resize(internal_modes);
  d.im.resize(internal_modes);
  for (std::size_t j = 0; j < internal_modes; ++j) {
    d.re[j] = sigma * normal();
    d.im[j] = sigma * normal();
  }
  // The phase from a second stream of the same seed (the golden ratio's bits apart).
  std::mt19937_64 phase(seed ^ 0x9E3779B97F4A7C15ull);
  d.phase = static_cast<double>(phase() >> 11) * 0x1p-53;
  return d;
}

// sum_j |g_j| |C_j| / (sqrt(m_1) omega_j): particle 1 never strays further from the c.m. line.
inline double excursion_bound(const std::vector<double>& g, const std::vector<double>& omega,
                              const ThermalDraw& d, double first_mass) {
  long double b = 0;
  for (std::size_t j = 0; j < d.re.size(); ++j)
    b += std::abs(g[j + 1]) * std::hypot(d.re[j], d.im[j]) / omega[j + 1];
  return static_cast<double>(b / std::sqrt(static_cast<long double>(first_mass)));
}

}  // namespace restitution::engine

#include "restitution/chain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "restitution/errors.hpp"

namespace restitution {
namespace {

void require_size(std::size_t n) {
  if (n < 2) throw InputError("n", "a chain needs at least 2 particles, got " + std::to_string(n));
}

}  // namespace

double Chain::total_mass() const noexcept {
  double sum = 0.0;
  for (double m : masses) sum += m;
  return sum;
}

bool Chain::equal_masses() const noexcept {
  return std::all_of(masses.begin(), masses.end(), [&](double m) { return m == masses.front(); });
}

bool Chain::homogeneous() const noexcept {
  return equal_masses() && std::all_of(springs.begin(), springs.end(),
                                       [&](double k) { return k == springs.front(); });
}

double series_stiffness(const Chain& chain) {
  double compliance = 0.0;
  for (double k : chain.springs) compliance += 1.0 / k;
  return 1.0 / compliance;
}

void validate(const Chain& chain) {
  require_size(chain.size());
  if (chain.springs.size() != chain.size() - 1) {
    throw InputError("springs", "has " + std::to_string(chain.springs.size()) +
                                    " entries, expected " + std::to_string(chain.size() - 1) +
                                    " (one fewer than masses)");
  }
  auto check_positive = [](const std::vector<double>& values, const char* field) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!(values[i] > 0.0 && values[i] < std::numeric_limits<double>::infinity()))  // (cheap)
        require_positive(values[i], std::string(field) + "[" + std::to_string(i) + "]");
    }
  };
  check_positive(chain.masses, "masses");
  check_positive(chain.springs, "springs");
  require_positive(chain.spacing, "spacing");
}

Chain homogeneous(std::size_t n, double k) {
  require_size(n);
  require_positive(k, "k");
  Chain chain;
  chain.masses.assign(n, 1.0);
  chain.springs.assign(n - 1, k);
  chain.name = "homogeneous(n=" + std::to_string(n) + ", k=" + format_number(k) + ")";
  return chain;
}

Chain cushioned(std::size_t n, double ratio) {
  require_size(n);
  if (!std::isfinite(ratio) || ratio <= 0.0 || ratio > 1.0) {
    throw InputError("ratio", "k_w / k_s must lie in (0, 1], got " + format_number(ratio));
  }
  const std::size_t springs = n - 1;
  const std::size_t weak = springs / 2;  // floor((n-1)/2) wall-side springs
  const std::size_t stiff = springs - weak;
  // sum 1/k_i = weak / (ratio k_s) + stiff / k_s = 1  =>  k_s = weak / ratio + stiff.
  const double k_stiff = static_cast<double>(weak) / ratio + static_cast<double>(stiff);
  const double k_weak = ratio * k_stiff;
  Chain chain;
  chain.masses.assign(n, 1.0);
  chain.springs.assign(springs, k_stiff);
  std::fill_n(chain.springs.begin(), weak, k_weak);
  chain.name = "cushioned(n=" + std::to_string(n) + ", ratio=" + format_number(ratio) + ")";
  return chain;
}

Chain random_chain(std::size_t n, std::uint64_t seed, double spread, double mass_spread) {
  require_size(n);
  auto check_spread = [](double s, const char* field) {
    if (!std::isfinite(s) || s < 0.0 || s >= 1.0) {
      throw InputError(field, "must lie in [0, 1), got " + format_number(s));
    }
  };
  check_spread(spread, "spread");
  check_spread(mass_spread, "mass_spread");
  std::mt19937_64 engine(seed);
  // 53 random bits -> u in [0, 1); std::uniform_real_distribution is not portable across libraries.
  auto uniform = [&] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  Chain chain;
  chain.springs.resize(n - 1);
  for (double& k : chain.springs) k = 1.0 + spread * (2.0 * uniform() - 1.0);
  chain.masses.resize(n);
  for (double& m : chain.masses) m = 1.0 + mass_spread * (2.0 * uniform() - 1.0);
  chain.name = "random(n=" + std::to_string(n) + ", seed=" + std::to_string(seed) +
               ", spread=" + format_number(spread) + ", mass_spread=" + format_number(mass_spread) +
               ")";
  return chain;
}

// D x = P e_1 (P removes the c.m. part) is, in particle coordinates u = M^-1/2 x, the free
// chain loaded by f_i = sqrt(m_1) (delta_i1 - m_i / M): a pull on particle 1 balanced by a uniform
// inertial load. Force balance gives the spring tensions tau_i = -sqrt(m_1) (1 - S_i / M), S_i the
// mass of particles 1..i; stretches are tau_i / k_i; sum m_i u_i = 0 fixes the rigid shift.
std::vector<double> first_particle_response(const Chain& chain) {
  validate(chain);
  const std::size_t n = chain.size();
  const double mass = chain.total_mass(), root_m1 = std::sqrt(chain.masses[0]);
  std::vector<long double> offset(n, 0.0L);  // u_i - u_1
  long double partial_mass = 0, weighted = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    partial_mass += chain.masses[i];
    const long double tension = -root_m1 * (1.0L - partial_mass / mass);
    offset[i + 1] = offset[i] + tension / chain.springs[i];
    weighted += chain.masses[i + 1] * offset[i + 1];
  }
  const long double u1 = -weighted / mass;
  std::vector<double> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = static_cast<double>(u1 + offset[i]);
  return u;
}

}  // namespace restitution

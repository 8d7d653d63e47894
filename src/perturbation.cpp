#include "restitution/perturbation.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "restitution/errors.hpp"

namespace restitution {
namespace {
void check(const Chain& chain, const Spectrum& free, double zeta) {
  validate(chain);
  check_spectrum(chain, free);
  require_positive(zeta, "zeta");
}
}  // namespace

std::vector<double> first_order_frequencies(const Chain& chain, const Spectrum& free, double zeta) {
  check(chain, free, zeta);
  const double rho = zeta / chain.masses[0];
  std::vector<double> omega(free.size());
  for (std::size_t j = 0; j < free.size(); ++j) {
    omega[j] = std::sqrt(free.omega[j] * free.omega[j] + rho * free.g[j] * free.g[j]);
  }
  return omega;
}

std::vector<double> first_order_amplitudes(const Chain& chain, const Spectrum& free, double zeta) {
  check(chain, free, zeta);
  const double rho = zeta / chain.masses[0];
  std::vector<double> ratio(free.size(), 1.0);
  for (std::size_t j = 1; j < free.size(); ++j) {
    ratio[j] = rho * free.g[0] * free.g[j] / (free.omega[j] * free.omega[j]);
  }
  return ratio;
}

double perturbative_inelasticity(const Chain& chain, const Spectrum& free, double zeta) {
  check(chain, free, zeta);
  long double sum = 0;  // sum_{j>=2} g_j^2 / omega_j^4, smallest terms first for a clean sum
  for (std::size_t j = free.size() - 1; j >= 1; --j) {
    const long double w2 = static_cast<long double>(free.omega[j]) * free.omega[j];
    sum += static_cast<long double>(free.g[j]) * free.g[j] / (w2 * w2);
  }
  return static_cast<double>(static_cast<long double>(zeta) * zeta /
                             (chain.masses[0] * chain.total_mass()) * sum);
}

double perturbative_inelasticity_static(const Chain& chain, double zeta) {
  const std::vector<double> u = first_particle_response(chain);
  long double sum = 0;
  for (std::size_t i = 0; i < u.size(); ++i)
    sum += static_cast<long double>(chain.masses[i]) * u[i] * u[i];
  return static_cast<double>(static_cast<long double>(zeta) * zeta /
                             (chain.masses[0] * chain.total_mass()) * sum);
}

double asymptotic_inelasticity(std::size_t n, double k, double zeta) {
  const double dn = static_cast<double>(n);
  return 2.0 * zeta * zeta * dn * dn / (3.0 * std::pow(std::numbers::pi, 4) * k * k);
}

PerturbativeResult perturbation_theory(const Chain& chain, const Spectrum& free, double zeta) {
  PerturbativeResult r;
  r.inelasticity_perturbative = perturbative_inelasticity(chain, free, zeta);
  r.eta_perturbative = 1.0 - r.inelasticity_perturbative;
  r.inelasticity_asymptotic = std::numeric_limits<double>::quiet_NaN();
  r.eta_asymptotic = std::numeric_limits<double>::quiet_NaN();
  if (chain.homogeneous()) {
    r.inelasticity_asymptotic =
        asymptotic_inelasticity(chain.size(), chain.springs[0] / chain.masses[0], zeta);
    r.eta_asymptotic = 1.0 - r.inelasticity_asymptotic;
  }
  r.lowest_frequency_first_order = first_order_frequencies(chain, free, zeta)[0];
  return r;
}

}  // namespace restitution

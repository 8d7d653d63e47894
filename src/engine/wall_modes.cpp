#include "engine/wall_modes.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "restitution/errors.hpp"

// LAPACK's secular-equation root finder (auxiliary routine of dstedc; no LAPACKE wrapper).
extern "C" void dlaed4_(const int* n, const int* i, const double* d, const double* z, double* delta,
                        const double* rho, double* dlam, int* info);

namespace restitution::engine {

WallModes::WallModes(const Spectrum& free, double rho) {
  if (!(std::isfinite(rho) && rho > 0.0)) throw InputError("zeta", "must be positive and finite");
  const std::size_t n = free.size();
  d_.resize(n);
  for (std::size_t k = 0; k < n; ++k) d_[k] = free.omega[k] * free.omega[k];
  // Deflation (LAPACK dlaed2's test): a mode whose coupling rho |g_k| is below rounding of the
  // matrix does not move.
  const double scale = std::max(d_.back(), rho);
  const double tol = 8.0 * DBL_EPSILON * scale;
  for (std::size_t k = 0; k < n; ++k)
    (rho * std::abs(free.g[k]) <= tol ? deflated_ : active_).push_back(k);
  const std::size_t m = active_.size();
  std::vector<double> d(m), z(m);
  long double norm2 = 0;
  for (std::size_t a = 0; a < m; ++a) {
    d[a] = d_[active_[a]];
    norm2 += static_cast<long double>(free.g[active_[a]]) * free.g[active_[a]];
  }
  const double znorm = static_cast<double>(std::sqrt(norm2));
  for (std::size_t a = 0; a < m; ++a) z[a] = free.g[active_[a]] / znorm;
  const double rho_n = rho * znorm * znorm;  // dlaed4 wants |z| = 1

  // Roots and their offsets from the nearest pole.
  std::vector<double> lambda(m), deltas(m);
  origin_.resize(m);
  origin_delta_.resize(m);
  const int mi = static_cast<int>(m);
  for (std::size_t r = 0; r < m; ++r) {
    const int index = static_cast<int>(r) + 1;
    double lam = 0.0;
    if (m <= 2) {
      // dlaed4 returns d_j - lambda in DELTA only for n > 2 (for n = 2, DLAED5's normalised
      // eigenvector; for n = 1, 1): the roots of one or two poles in closed form instead, each
      // offset from its pole without cancellation. With D = d_2 - d_1, |z| = 1 and
      // S = sqrt((rho - D)^2 + 4 rho D z_2^2): lambda_1 - d_1 = 2 rho z_1^2 D / (D + rho + S),
      // d_2 - lambda_1 = ((D - rho) + S) / 2, lambda_2 - d_2 = ((rho - D) + S) / 2, the last two
      // written as 2 rho z_2^2 D / (S + |D - rho|) where their sum would cancel.
      if (m == 1) {
        deltas[0] = -rho_n;
        lam = d[0] + rho_n;
      } else {
        const double gap = d[1] - d[0], z2 = z[1] * z[1], z1 = z[0] * z[0];
        const double root = std::sqrt((rho_n - gap) * (rho_n - gap) + 4.0 * rho_n * gap * z2);
        const double small = 2.0 * rho_n * z2 * gap;
        const double below = gap >= rho_n ? 0.5 * ((gap - rho_n) + root)
                                          : small / (root + (rho_n - gap));  // d_2 - lambda_1
        const double above = rho_n >= gap ? 0.5 * ((rho_n - gap) + root)
                                          : small / (root + (gap - rho_n));  // lambda_2 - d_2
        if (r == 0) {
          const double tau = 2.0 * rho_n * z1 * gap / (gap + rho_n + root);  // lambda_1 - d_1
          deltas[0] = -tau;
          deltas[1] = below;
          lam = tau <= below ? d[0] + tau : d[1] - below;
        } else {
          deltas[0] = -(gap + above);
          deltas[1] = -above;
          lam = d[1] + above;
        }
      }
    } else {
      int info = 0;
      dlaed4_(&mi, &index, d.data(), z.data(), deltas.data(), &rho_n, &lam, &info);
      if (info != 0)
        throw std::runtime_error("wall modes: LAPACK dlaed4 failed, info = " +
                                 std::to_string(info));
    }
    lambda[r] = lam;
    std::size_t o = 0;
    for (std::size_t a = 1; a < m; ++a) {
      if (std::abs(deltas[a]) < std::abs(deltas[o])) o = a;
    }
    origin_[r] = o;
    origin_delta_[r] = deltas[o];
  }
  // Loewner's formula: zhat_a^2 = prod_r (lambda_r - d_a) / (rho_n prod_{b != a} (d_b - d_a)),
  // paired so that every factor is in (0, 1): lambda_r lies in (d_r, d_{r+1}).
  auto delta_at = [&](std::size_t r, std::size_t a) {
    return (d[a] - d[origin_[r]]) + origin_delta_[r];
  };
  zhat_.resize(m);
  for (std::size_t a = 0; a < m; ++a) {
    long double p = -delta_at(m - 1, a) / rho_n;  // (lambda_{m-1} - d_a) / rho
    for (std::size_t r = 0; r + 1 < m; ++r) {
      const std::size_t b =
          r < a ? r : r + 1;  // pair lambda_r with d_r (r < a) or d_{r+1} (r >= a)
      p *= static_cast<long double>(-delta_at(r, a)) / (d[b] - d[a]);
    }
    zhat_[a] = std::copysign(static_cast<double>(std::sqrt(std::max(p, 0.0L))), z[a]);
  }
  // Norms of u_r(a) ~ zhat_a / delta_ra.
  inv_norm_.resize(m);
  for (std::size_t r = 0; r < m; ++r) {
    long double s = 0;
    for (std::size_t a = 0; a < m; ++a) {
      const long double q = zhat_[a] / delta_at(r, a);
      s += q * q;
    }
    inv_norm_[r] = static_cast<double>(1.0L / std::sqrt(s));
  }

  // The wall spectrum: secular roots and deflated modes, ascending.
  struct Entry {
    double lambda;
    bool secular;
    std::size_t source;
  };
  std::vector<Entry> entries;
  for (std::size_t r = 0; r < m; ++r) entries.push_back({lambda[r], true, r});
  for (std::size_t k : deflated_) entries.push_back({d_[k], false, k});
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& x, const Entry& y) { return x.lambda < y.lambda; });
  wall_.solver = free.solver + " + secular (dlaed4)";
  wall_.omega.resize(n);
  wall_.g.resize(n);
  secular_.resize(n);
  source_.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    wall_.omega[j] = std::sqrt(entries[j].lambda);
    secular_[j] = entries[j].secular;
    source_[j] = entries[j].source;
  }
  // g'_j = sum_k (e'_j . e_k) g_k, with u_r(a) = -zhat_a / (delta_ra |.|) so that g'_j > 0.
  for (std::size_t j = 0; j < n; ++j) {
    if (!secular_[j]) {
      wall_.g[j] = std::abs(free.g[source_[j]]);
      continue;
    }
    const std::size_t r = source_[j];
    long double s = 0;
    for (std::size_t a = 0; a < m; ++a) s += zhat_[a] / delta_at(r, a) * free.g[active_[a]];
    wall_.g[j] = static_cast<double>(-s * inv_norm_[r]);
  }
  long double total = 0;
  for (double g : wall_.g) total += static_cast<long double>(g) * g;
  wall_.completeness_error = static_cast<double>(total - 1.0L);
  if (!(std::abs(wall_.completeness_error) < 1e-8)) {
    throw std::runtime_error("wall modes: first components fail completeness (sum g'^2 - 1 = " +
                             std::to_string(wall_.completeness_error) + ")");
  }
}

double WallModes::delta(std::size_t r, std::size_t a) const {
  return (d_[active_[a]] - d_[active_[origin_[r]]]) + origin_delta_[r];
}

double WallModes::overlap(std::size_t j, std::size_t k) const {
  if (!secular_[j]) return source_[j] == k ? (wall_.g[j] >= 0 ? 1.0 : -1.0) : 0.0;
  const auto it = std::lower_bound(active_.begin(), active_.end(), k);
  if (it == active_.end() || *it != k) return 0.0;
  const std::size_t a = static_cast<std::size_t>(it - active_.begin()), r = source_[j];
  return -zhat_[a] / delta(r, a) * inv_norm_[r];
}

void WallModes::to_wall(const std::vector<double>& a, const std::vector<double>& b,
                        std::vector<double>& a_out, std::vector<double>& b_out) const {
  const std::size_t n = size(), m = active_.size();
  a_out.assign(n, 0.0);
  b_out.assign(n, 0.0);
  std::vector<double> a_act(m), b_act(m), d_act(m);
  for (std::size_t i = 0; i < m; ++i) {
    a_act[i] = a[active_[i]];
    b_act[i] = b[active_[i]];
    d_act[i] = d_[active_[i]];
  }
  for (std::size_t j = 0; j < n; ++j) {
    if (!secular_[j]) {
      a_out[j] = a[source_[j]];
      b_out[j] = b[source_[j]];
      continue;
    }
    const std::size_t r = source_[j];
    const double base = d_act[origin_[r]], shift = origin_delta_[r];
    double sa = 0, sb = 0;
#pragma omp simd reduction(+ : sa, sb)
    for (std::size_t i = 0; i < m; ++i) {
      const double w = zhat_[i] / ((d_act[i] - base) + shift);
      sa += w * a_act[i];
      sb += w * b_act[i];
    }
    a_out[j] = -sa * inv_norm_[r];
    b_out[j] = -sb * inv_norm_[r];
  }
}

void WallModes::to_free(const std::vector<double>& a, const std::vector<double>& b,
                        std::vector<double>& a_out, std::vector<double>& b_out) const {
  const std::size_t n = size(), m = active_.size();
  a_out.assign(n, 0.0);
  b_out.assign(n, 0.0);
  std::vector<double> a_act(m, 0.0), b_act(m, 0.0), d_act(m);
  for (std::size_t i = 0; i < m; ++i) d_act[i] = d_[active_[i]];
  for (std::size_t j = 0; j < n; ++j) {
    if (!secular_[j]) {
      a_out[source_[j]] = a[j];
      b_out[source_[j]] = b[j];
      continue;
    }
    const std::size_t r = source_[j];
    const double base = d_act[origin_[r]], shift = origin_delta_[r];
    const double ca = -a[j] * inv_norm_[r], cb = -b[j] * inv_norm_[r];
#pragma omp simd
    for (std::size_t i = 0; i < m; ++i) {
      const double w = zhat_[i] / ((d_act[i] - base) + shift);
      a_act[i] += w * ca;
      b_act[i] += w * cb;
    }
  }
  for (std::size_t i = 0; i < m; ++i) {
    a_out[active_[i]] = a_act[i];
    b_out[active_[i]] = b_act[i];
  }
}

}  // namespace restitution::engine

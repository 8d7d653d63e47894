#include "reproduce/asymptote_theory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

namespace restitution::reproduction {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double ai0 = 0.355028053887817239260;         // Ai(0) = 1 / (3^(2/3) Gamma(2/3))
constexpr double ai0_prime = -0.258819403792806798405;  // Ai'(0) = -1 / (3^(1/3) Gamma(1/3))
constexpr double upper = 14.0;                          // Ai(14) ~ 1e-17: the integrals stop here
constexpr int order = 16;                               // Gauss-Legendre points per panel

// Gauss-Legendre nodes and weights on [-1, 1]: Newton on P_order from the Chebyshev guess.
struct Rule {
  std::array<double, order> x{}, w{};
};
const Rule& rule() {
  static const Rule r = [] {
    Rule g;
    for (int i = 0; i < order; ++i) {
      double z = std::cos(pi * (i + 0.75) / (order + 0.5)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;
        for (int m = 2; m <= order; ++m) {
          const double p2 = ((2 * m - 1) * z * p1 - (m - 1) * p0) / m;
          p0 = p1, p1 = p2;
        }
        dp = order * (z * p1 - p0) / (z * z - 1);
        const double step = p1 / dp;
        z -= step;
        if (std::abs(step) < 1e-16) break;
      }
      g.x[static_cast<std::size_t>(i)] = z;
      g.w[static_cast<std::size_t>(i)] = 2 / ((1 - z * z) * dp * dp);
    }
    return g;
  }();
  return r;
}

// sum over panels of [from, to] (each at most `width` wide) of the panel's Gauss-Legendre sum.
double integrate(const std::function<double(double)>& f, double from, double to, double width) {
  const auto panels = static_cast<int>(std::ceil((to - from) / width));
  const double h = (to - from) / panels;
  const Rule& g = rule();
  double sum = 0;
  for (int p = 0; p < panels; ++p) {
    const double mid = from + (p + 0.5) * h;
    for (std::size_t i = 0; i < order; ++i) sum += 0.5 * h * g.w[i] * f(mid + 0.5 * h * g.x[i]);
  }
  return sum;
}

// Maclaurin series of Ai and Ai': a_{m+3} = a_m / ((m + 3)(m + 2)) from Ai'' = x Ai.
void airy_series(double x, double& value, double& slope) {
  std::array<double, 3> a = {ai0, ai0_prime, 0.0};  // a_m, a_{m+1}, a_{m+2}
  double power = 1, v = 0, s = 0;                   // power = x^m
  for (int m = 0; m < 400; ++m) {
    const double term = a[0] * power;
    v += term;
    if (m > 0) s += m * a[0] * power / x;
    const double next = a[0] / ((m + 3.0) * (m + 2.0));
    a = {a[1], a[2], next};
    power *= x;
    if (m > 6 && std::abs(term) < 1e-19 * std::abs(v) && std::abs(a[0] * power) < 1e-19) break;
  }
  value = v;
  slope = x == 0 ? ai0_prime : s;
}

}  // namespace

double airy_ai(double x) {
  if (x <= 2) {
    double v = 0, s = 0;
    airy_series(x, v, s);
    return v;
  }
  const double zeta = 2.0 / 3.0 * x * std::sqrt(x);
  return std::sqrt(x / 3) * std::cyl_bessel_k(1.0 / 3.0, zeta) / pi;
}

double airy_ai_prime(double x) {
  if (x <= 2) {
    double v = 0, s = 0;
    // The series' derivative term m a_m x^(m-1) is summed as m a_m x^m / x, which needs x != 0.
    if (x == 0) return ai0_prime;
    airy_series(x, v, s);
    return s;
  }
  const double zeta = 2.0 / 3.0 * x * std::sqrt(x);
  return -x * std::cyl_bessel_k(2.0 / 3.0, zeta) / (pi * std::sqrt(3.0));
}

double airy_tail(double x) {
  return x >= upper ? 0.0 : integrate(airy_ai, x, upper, 0.5);
}

namespace {

// x_0 by Newton: d/dx int_x^inf Ai = -Ai(x), and Ai > 0 on [-2, inf), so the root is simple.
double half_point() {
  double x = -0.4;
  for (int it = 0; it < 50; ++it) {
    const double step = (airy_tail(x) - 0.5) / airy_ai(x);
    x += step;
    if (std::abs(step) < 1e-15) break;
  }
  return x;
}

// The nodes and weights (times Ai) of int_{x0}^upper Ai(x) e^{-i k x} dx. Panels of 0.5: at
// k <= 20 a panel holds at most 10 radians, which 16 points integrate to ~1e-13.
struct TruncatedAiry {
  std::vector<double> x, w;
  explicit TruncatedAiry(double x0) {
    const auto panels = static_cast<int>(std::ceil((upper - x0) / 0.5));
    const double h = (upper - x0) / panels;
    const Rule& g = rule();
    for (int p = 0; p < panels; ++p)
      for (std::size_t i = 0; i < order; ++i) {
        const double u = x0 + (p + 0.5) * h + 0.5 * h * g.x[i];
        x.push_back(u);
        w.push_back(0.5 * h * g.w[i] * airy_ai(u));
      }
  }
  std::complex<double> transform(double k) const {
    double re = 0, im = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      re += w[i] * std::cos(k * x[i]);
      im -= w[i] * std::sin(k * x[i]);
    }
    return {re, im};
  }
};

double cached_half_point() {
  static const double x0 = half_point();
  return x0;
}

const TruncatedAiry& truncated() {
  static const TruncatedAiry t(cached_half_point());
  return t;
}

// int_0^K f(k) dk over panels that end on every integer k, each at most
// resolution * min(1/4, 4 / (k^2 + 1)) wide: |B|^2 oscillates as cos(k^3/3 + ...), whose phase
// moves by k^2 per unit k, so a panel holds at most ~4 radians. `cumulative[m]` is the integral
// to k = m.
std::vector<double> cumulative_integral(const std::function<double(double)>& f, int K,
                                        double resolution) {
  std::vector<double> cumulative(static_cast<std::size_t>(K) + 1, 0.0);
  for (int m = 0; m < K; ++m) {
    const double top = m + 1.0;
    const double width = resolution * std::min(0.25, 4 / (top * top + 1));
    cumulative[static_cast<std::size_t>(m) + 1] =
        cumulative[static_cast<std::size_t>(m)] + integrate(f, m, top, width);
  }
  return cumulative;
}

double lost_energy_density(double k) {
  return std::norm(end_factor(k)) / (k * k);
}
double sharp_end_density(double k) {
  const double s = std::sin(k * k * k / 6);
  return 4 * s * s / (k * k);  // |1 - e^{-i k^3/3}|^2 = 4 sin^2(k^3/6)
}

// int_K^inf |B|^2 / k^2 dk from B's expansion at large k. Integration by parts gives
// F(k) = int_{x0}^inf Ai e^{-ikx} = e^{-ik x0} (-i Ai/k - Ai'/k^2 + i x0 Ai/k^3 + ...) (values at
// x0), so |B|^2 = 1 - 4 Re(e^{-ik^3/3} F) + 4 |F|^2: the smooth part integrates to
// 1/K + 4 Ai^2 / (3 K^3) + 4 (Ai'^2 - 2 x0 Ai^2) / (5 K^5); the oscillating part
// Re(h e^{-i psi}), psi = k^3/3 + k x0, h = 4 i Ai/k^3 + 4 Ai'/k^4, to
// Re(h(K) e^{-i psi(K)} / (i psi'(K))). What is left is O(K^-7).
double lost_energy_tail(double K, double x0) {
  const double ai = airy_ai(x0), aip = airy_ai_prime(x0);
  const double smooth = 1 / K + 4 * ai * ai / (3 * std::pow(K, 3)) +
                        4 * (aip * aip - 2 * x0 * ai * ai) / (5 * std::pow(K, 5));
  const std::complex<double> h(4 * aip / std::pow(K, 4), 4 * ai / std::pow(K, 3));
  const double psi = K * K * K / 3 + K * x0, dpsi = K * K + x0;
  const std::complex<double> i(0, 1);
  return smooth + std::real(h * std::exp(-i * psi) / (i * dpsi));
}
// |B_14|^2 = 2 - 2 cos(k^3/3): int_K^inf = 2/K + 2 sin(K^3/3) / K^4 - 8 cos(K^3/3) / K^7
// + O(K^-10) (by parts twice, d sin(k^3/3) = k^2 cos(k^3/3) dk).
double sharp_end_tail(double K) {
  const double c = K * K * K / 3;
  return 2 / K + 2 * std::sin(c) / std::pow(K, 4) - 8 * std::cos(c) / std::pow(K, 7);
}

struct Quadrature {
  double value = 0, error = 0;
  std::vector<double> cumulative;  // the fine run's, to integer k
  double total = 0;                // the fine run's integral to infinity, unscaled
};

// (2 / (pi a)) int_0^inf f: the integral to K = 20 plus the tail, at two resolutions; the error
// is the resolution's change plus the change when the integral stops at K = 16 instead.
Quadrature scaled_integral(const std::function<double(double)>& f,
                           const std::function<double(double)>& tail) {
  const double a = std::cbrt(4.0), scale = 2 / (pi * a);
  constexpr int K = 20, K_short = 16;
  const std::vector<double> coarse = cumulative_integral(f, K, 1.0);
  Quadrature q;
  q.cumulative = cumulative_integral(f, K, 0.5);
  q.total = q.cumulative[K] + tail(K);
  const double at_short = q.cumulative[K_short] + tail(K_short);
  q.value = scale * q.total;
  q.error = scale * (std::abs(q.total - (coarse[K] + tail(K))) + std::abs(q.total - at_short));
  return q;
}

// The k below which `share` of the integral lies, by bisection inside the integer interval
// that holds it (the fine run's cumulative sums to integer k).
double quantile(const Quadrature& q, const std::function<double(double)>& f, double share) {
  const double want = share * q.total;
  std::size_t m = 0;
  while (m + 1 < q.cumulative.size() && q.cumulative[m + 1] < want) ++m;
  double lo = static_cast<double>(m), hi = lo + 1;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double c = q.cumulative[m] + integrate(f, static_cast<double>(m), mid, 0.02);
    (c < want ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double end_profile(double tau) {
  const double x = -std::cbrt(4.0) * tau;  // S(a tau) = int_{-a tau}^inf Ai
  if (x <= cached_half_point()) return 0.0;
  return 1 - 2 * airy_tail(x);
}

std::complex<double> end_factor(double k) {
  const std::complex<double> i(0, 1);
  return 1.0 - 2.0 * std::exp(-i * (k * k * k / 3)) * truncated().transform(k);
}

AsymptoteTheory asymptote_theory() {
  AsymptoteTheory t;
  t.a = std::cbrt(4.0);
  t.x0 = cached_half_point();
  t.tau0 = -t.x0 / t.a;
  const double x0 = t.x0;
  const Quadrature lost =
      scaled_integral(lost_energy_density, [x0](double K) { return lost_energy_tail(K, x0); });
  const Quadrature sharp = scaled_integral(sharp_end_density, sharp_end_tail);
  t.A_inf = lost.value;
  t.A_inf_error = lost.error;
  t.A_sharp = sharp.value;
  t.A_sharp_error = sharp.error;
  const double d = airy_ai_prime(t.x0);
  t.low_mode = 4 * d * d / (t.a * t.a);
  t.omega50 = t.a * quantile(lost, lost_energy_density, 0.5);
  t.omega90 = t.a * quantile(lost, lost_energy_density, 0.9);
  return t;
}

}  // namespace restitution::reproduction

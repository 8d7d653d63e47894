#include "engine/two_chains.hpp"

#include <algorithm>

#include "engine/thermal_draw.hpp"

namespace restitution::engine {

ContactModes::ContactModes(const Chain& chain, const Spectrum& spectrum, double velocity)
    : mass_(chain.total_mass()), m_c_(chain.masses.front()) {
  const std::size_t n = spectrum.size();
  omega_.assign(spectrum.omega.begin() + 1, spectrum.omega.end());
  h_.resize(n - 1);
  const double root_m = std::sqrt(m_c_);
  long double compliance = 0;
  for (std::size_t j = 1; j < n; ++j) {
    h_[j - 1] = spectrum.g[j] / root_m;
    compliance += static_cast<long double>(spectrum.g[j]) * spectrum.g[j] /
                  (static_cast<long double>(spectrum.omega[j]) * spectrum.omega[j]);
  }
  compliance_ = static_cast<double>(compliance);
  re_.assign(n - 1, 0.0L);
  im_.assign(n - 1, 0.0L);
  v_ = velocity;
}

void ContactModes::add_jet(long double tau, double sign, long double (&jet)[4]) const {
  long double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  const double t = static_cast<double>(tau);
  for (std::size_t j = 0; j < omega_.size(); ++j) {
    const double w = omega_[j];
    const double c = std::cos(w * t), s = std::sin(w * t);
    // z = C e^{-i w tau}
    const long double zr = re_[j] * c + im_[j] * s, zi = im_[j] * c - re_[j] * s;
    const long double h = h_[j];
    s0 += h * zr / w;
    s1 += h * zi;
    s2 -= h * w * zr;
    s3 -= h * w * w * zi;
  }
  jet[0] += sign * (y_ + v_ * tau + s0);
  jet[1] += sign * (v_ + s1);
  jet[2] += sign * s2;
  jet[3] += sign * s3;
}

void ContactModes::add_bounds(double (&b)[4]) const {
  long double b0 = 0, b1 = 0, b2 = 0, b3 = 0;
  for (std::size_t j = 0; j < omega_.size(); ++j) {
    const long double a = std::abs(h_[j]) * std::hypot(re_[j], im_[j]), w = omega_[j];
    b0 += a / w;
    b1 += a;
    b2 += a * w;
    b3 += a * w * w;
  }
  b[0] += static_cast<double>(b0);
  b[1] += static_cast<double>(b1);
  b[2] += static_cast<double>(b2);
  b[3] += static_cast<double>(b3);
}

void ContactModes::kick(long double tau, long double dp) {
  const double t = static_cast<double>(tau);
  for (std::size_t j = 0; j < omega_.size(); ++j) {
    const double w = omega_[j];
    const double c = std::cos(w * t), s = std::sin(w * t);
    const long double zr = re_[j] * c + im_[j] * s, zi = im_[j] * c - re_[j] * s;
    re_[j] = zr;
    im_[j] = zi + h_[j] * dp;  // C_j += i h_j dp
  }
  y_ += v_ * tau;
  v_ += dp / mass_;
}

double ContactModes::internal_energy() const {
  long double e = 0;
  for (std::size_t j = 0; j < omega_.size(); ++j) e += 0.5L * (re_[j] * re_[j] + im_[j] * im_[j]);
  return static_cast<double>(e);
}

double ContactModes::total_energy() const {
  return static_cast<double>(0.5L * mass_ * v_ * v_) + internal_energy();
}

double ContactModes::reach() const {
  return std::sqrt(2.0 * internal_energy() * compliance_ / m_c_);
}

std::vector<double> ContactModes::mode_energies() const {
  std::vector<double> e{static_cast<double>(0.5L * mass_ * v_ * v_)};
  for (std::size_t j = 0; j < omega_.size(); ++j)
    e.push_back(static_cast<double>(0.5L * (re_[j] * re_[j] + im_[j] * im_[j])));
  return e;
}

// The first s > 0 where p(s) = g0 + g1 s + g2 s^2 / 2 - b3 s^3 / 6 vanishes, from below (p is a
// lower bound of the gap: no root of the gap lies before it). p' is a concave parabola, so p
// falls, rises and falls at most once each: the root is unique on each monotone piece, and
// bisection there finds the first one. g0 <= 0 with g1 > 0 (just after a contact, or a graze):
// the root of p / s, the gap's first return to 0 after a touch.
double safe_step(double g0, double g1, double g2, double b3) {
  const auto p = [&](double s) { return g0 + s * (g1 + s * (0.5 * g2 - s * b3 / 6.0)); };
  const double tiny = std::numeric_limits<double>::min();
  b3 = std::max(b3, tiny);
  if (g0 <= 0.0) {  // q(s) = g1 + g2 s / 2 - b3 s^2 / 6, q(0) = g1 > 0, concave
    const double a = b3 / 6.0, half = 0.25 * g2, root = std::sqrt(half * half + a * g1);
    return half >= 0.0 ? (half + root) / a : g1 / (root - half);  // (no cancellation)
  }
  double lo = 0.0;
  const double disc = g2 * g2 + 2.0 * b3 * g1;
  if (disc >= 0.0) {
    // The roots of p' without cancellation: q / b3 and -2 g1 / q.
    const double q = g2 + std::copysign(std::sqrt(disc), g2);
    const double r1 = q / b3, r2 = q != 0.0 ? -2.0 * g1 / q : 0.0;
    const double s1 = std::min(r1, r2), s2 = std::max(r1, r2);
    if (s2 > 0.0 && !(s1 > 0.0 && p(s1) <= 0.0)) lo = s2;  // the root lies beyond the rise
    // else: p falls from 0 (to s1, where it is already <= 0, or throughout)
  }
  // A first bracket near the root: the linear part's root, or the cubic term's scale.
  double hi = lo > 0.0 ? 2.0 * lo : (g1 < 0.0 ? g0 / -g1 : std::cbrt(6.0 * g0 / b3));
  while (p(hi) > 0.0) hi *= 2.0;
  for (int it = 0; it < 2200; ++it) {  // (enough halvings for any double bracket)
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (p(mid) > 0.0 ? lo : hi) = mid;
  }
  return lo;
}

void ContactModes::thermalize(double temperature, std::uint64_t seed) {
  const ThermalDraw d = draw_thermal(omega_.size(), temperature, seed);
  for (std::size_t j = 0; j < omega_.size(); ++j) {
    re_[j] = d.re[j];
    im_[j] = d.im[j];
  }
  phase_ = d.phase;
}

double ContactModes::excursion_bound() const {
  long double b = 0;
  for (std::size_t j = 0; j < omega_.size(); ++j)
    b += std::abs(h_[j]) * std::hypot(re_[j], im_[j]) / omega_[j];
  return static_cast<double>(b);
}

}  // namespace restitution::engine

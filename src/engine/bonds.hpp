#pragma once
// MD's bond evaluators: the harmonic spring and the nonlinear bonds (conventions.md, "Beyond the
// paper"). Each has tension(i, r) = dV_i/dr (positive when stretched), energy(i, r) = V_i(r) with
// V_i(0) = 0 at its minimum, and two flags that pick its end-of-contact proof (md_end.hpp):
// `linear` (the harmonic chain's compliance bound) and `contact_only` (beads that only push). A
// nonlinear bond also has stiffness_floor(i, E): a kappa > 0 with V_i(r) >= kappa r^2 / 2 on the
// connected piece of {V_i <= E} around r = 0, or 0 where that piece is unbounded (the bond can
// break: no end-of-contact proof from it).
//
// Why the floor is min(k_i, 2 V(r_lo) / r_lo^2, 2 V(r_hi) / r_hi^2), [r_lo, r_hi] that piece:
// 2 V(r) / r^2 is linear in r for fpu-alpha (k + 2 alpha r / 3), even and monotone in |r| for
// fpu-beta (k + beta r^2 / 2), decreasing for toda ((e^-x - 1 + x) / x^2 = int_0^1 (1 - s)
// e^{-xs} ds, x = b r) and for lennard-jones (checked on a grid in tests/test_md.cpp), so its
// minimum over the piece is at an end (or is k_i itself).
#include <cmath>
#include <cstddef>
#include <limits>

namespace restitution::engine {

struct HarmonicBond {
  static constexpr bool linear = true, contact_only = false;
  const double* k;  // spring constants k_i
  double tension(std::size_t i, double stretch) const { return k[i] * stretch; }
  double energy(std::size_t i, double stretch) const { return 0.5 * k[i] * stretch * stretch; }
};

// The ends of the piece of {V <= E} around 0: bisection on each side after doubling out to a
// value above E. V must rise monotonically on each side up to its barrier (all bonds here do);
// a side where V turns down below E, or stays below E out to |r| = 2^60 r0, is unbounded.
template <class Bond>
double stiffness_floor_of(const Bond& bond, std::size_t i, double energy, double k) {
  if (!(energy > 0.0)) return k;
  const double r0 = std::sqrt(2.0 * energy / k);
  double kappa = k;
  for (const double side : {-1.0, 1.0}) {
    double lo = 0.0, hi = side * r0, v_lo = 0.0;
    int doublings = 0;
    while (true) {
      const double v = bond.energy(i, hi);
      if (!(v <= energy)) break;  // above E (or a singular +inf): the edge lies in (lo, hi]
      if (v < v_lo || ++doublings > 60) return 0.0;  // past a barrier below E, or no edge
      lo = hi;
      v_lo = v;
      hi *= 2.0;
    }
    for (int it = 0; it < 60; ++it) {  // V(lo) <= E < V(hi); V rises on [lo, hi]
      const double mid = 0.5 * (lo + hi);
      if (mid == lo || mid == hi) break;
      (bond.energy(i, mid) <= energy ? lo : hi) = mid;
    }
    // The true edge r* lies in (lo, hi], where the floor is 2 E / r*^2 >= 2 E / hi^2.
    kappa = std::min(kappa, 2.0 * energy / (hi * hi));
  }
  return kappa;
}

struct FpuAlphaBond {
  static constexpr bool linear = false, contact_only = false;
  const double* k;
  double alpha;
  double tension(std::size_t i, double r) const { return k[i] * r + alpha * r * r; }
  double energy(std::size_t i, double r) const { return r * r * (0.5 * k[i] + alpha * r / 3.0); }
  double stiffness_floor(std::size_t i, double e) const {
    return stiffness_floor_of(*this, i, e, k[i]);
  }
};

struct FpuBetaBond {
  static constexpr bool linear = false, contact_only = false;
  const double* k;
  double beta;
  double tension(std::size_t i, double r) const { return r * (k[i] + beta * r * r); }
  double energy(std::size_t i, double r) const {
    return r * r * (0.5 * k[i] + 0.25 * beta * r * r);
  }
  double stiffness_floor(std::size_t i, double e) const {
    return stiffness_floor_of(*this, i, e, k[i]);
  }
};

struct TodaBond {  // V = (a/b) (e^{-b r} - 1 + b r), k = a b
  static constexpr bool linear = false, contact_only = false;
  const double* a;
  const double* b;
  double tension(std::size_t i, double r) const { return -a[i] * std::expm1(-b[i] * r); }
  double energy(std::size_t i, double r) const {
    const double x = b[i] * r;
    // e^-x - 1 + x loses its digits to cancellation for small x: its series there.
    const double f =
        std::abs(x) < 1e-3 ? x * x * (0.5 - x / 6.0 + x * x / 24.0) : std::expm1(-x) + x;
    return a[i] / b[i] * f;
  }
  double stiffness_floor(std::size_t i, double e) const {
    return stiffness_floor_of(*this, i, e, a[i] * b[i]);
  }
};

struct LennardJonesBond {  // V = eps (z^12 - 2 z^6 + 1), z = l / (l + r), k = 72 eps / l^2
  static constexpr bool linear = false, contact_only = false;
  const double* eps;
  double l;  // the bond length at the minimum (the chain's spacing)
  double tension(std::size_t i, double r) const {
    const double z = l / (l + r), z6 = std::pow(z, 6);
    return 12.0 * eps[i] / l * z6 * z * (1.0 - z6);
  }
  double energy(std::size_t i, double r) const {
    if (!(r > -l)) return std::numeric_limits<double>::infinity();  // the beads cannot pass
    const double z6 = std::pow(l / (l + r), 6);
    // z^12 - 2 z^6 + 1 = (1 - z^6)^2: no cancellation near the minimum.
    return eps[i] * (1.0 - z6) * (1.0 - z6);
  }
  double stiffness_floor(std::size_t i, double e) const {
    return stiffness_floor_of(*this, i, e, 72.0 * eps[i] / (l * l));
  }
};

struct HertzBond {  // contact only: V = (2/5) k_H (-r)^(5/2) for r < 0
  static constexpr bool linear = false, contact_only = true;
  const double* k;
  double tension(std::size_t i, double r) const {
    return r < 0.0 ? -k[i] * (-r) * std::sqrt(-r) : 0.0;
  }
  double energy(std::size_t i, double r) const {
    return r < 0.0 ? 0.4 * k[i] * r * r * std::sqrt(-r) : 0.0;
  }
  double stiffness_floor(std::size_t, double) const { return 0.0; }  // beads part freely
};

}  // namespace restitution::engine

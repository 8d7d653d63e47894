#pragma once
// The first return of particle 1 to the wall after an impact (paper Eq. 13), found so that no
// earlier return can be missed.
//
// Between impacts y_1(tau) = Y + V tau + sum_j (h_j / omega_j) Re[C_j e^{-i omega_j tau}] is a
// sum of sinusoids, so its third derivative is bounded for all tau by
// B_3 = sum_j h_j |C_j| omega_j^2. From a point tau with computed y, y', y'' (each good to
// eps_k = band * eps * sum of |terms|), Taylor's theorem gives, for every delta >= 0,
//
//   y_1(tau + delta) >= (y - eps_0) + (y' - eps_1) delta + (y'' - eps_2) delta^2 / 2
//                       - B_3 delta^3 / 6.
//
// Advancing by the first positive root of that cubic (conservative advancement) can never step
// over a zero of y_1; the steps shrink cubically as a return approaches. Once y_1 is within the
// rounding band (y <= 2 eps_0), the local quadratic decides: if it reaches 0 the return is an
// impact at its first root (speed -y'); if not, the particle only grazed the wall within rounding
// (no impulse: a "graze") and the search goes on, now certifying y_1 > -2 eps_0.
//
// The end (docs/conventions.md): with V > 0 and R = B_0 = sum_j h_j |C_j| / omega_j the largest
// internal excursion of particle 1, y_1 >= Y + V tau - R > 0 for tau > (R - Y) / V, so the search
// stops there with the proof that no impact can follow ("receded").
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace restitution::engine {

// y_1 and its derivatives at one time, with the scale of their rounding errors.
template <class Real>
struct Jet {
  Real y = 0, dy = 0, d2y = 0;              // y_1, y_1', y_1''
  Real scale0 = 0, scale1 = 0, scale2 = 0;  // sums of |terms| of y, y', y'' (for the rounding band)
  Real err0 = 0, err1 = 0, err2 = 0;        // further error bounds (a Taylor model's remainder)
};

enum class ReturnOutcome {
  impact,   // the particle reaches the wall at tau with speed `speed`
  receded,  // proved: no contact is possible for any later time
  horizon,  // gave up after max_passes evaluations without proof either way
};

template <class Real>
struct Return {
  ReturnOutcome outcome = ReturnOutcome::horizon;
  Real tau = 0;            // time after the previous impact
  Real speed = 0;          // impact speed v = -y_1'(tau^-) > 0
  std::size_t passes = 0;  // evaluations of the jet (passes over the modes)
  std::size_t grazes = 0;  // tangential touches within the rounding band, no impulse
};

template <class Real>
struct ReturnBounds {
  Real third = 0;                                        // B_3 >= |y_1'''| for all tau
  Real tau_end = std::numeric_limits<Real>::infinity();  // no contact possible after it
};

template <class Real>
struct Flight {               // what a search needs right after an impact
  Jet<Real> start;            // y_1 and derivatives at the impact (y_1 ~ 0, y_1' = v)
  ReturnBounds<Real> bounds;  // B_3 and the end-of-contact time
};

// Rounding band, in units of eps * (sum of |terms|): covers the per-block sequential sums
// (mode_block terms), the pairwise combination and the few-ulp sin/cos (mode_sums.hpp).
inline constexpr double rounding_band = 512.0;

// The end of contact: y_1(tau) >= Y + V tau - B_0 for all tau (B_0 = sum_j h_j |C_j| / omega_j,
// the largest internal excursion of particle 1), so with V > 0 nothing can touch after
// (B_0 - Y) / V. The margin covers the rounding of B_0 and Y, computed in Real (T may be wider).
template <class Real, class T>
T receding_time(T bound0, T cm_position, T cm_velocity) {
  const T eps =
      static_cast<T>(std::numeric_limits<Real>::epsilon()) * static_cast<T>(rounding_band);
  const T reach = bound0 * (1 + eps) + eps * std::abs(cm_position);
  return std::max(T(0), (reach - cm_position) / cm_velocity);
}

// x^(1/3) for the root search's guesses and scales. For double in [1e-300, 1e300] in magnitude:
// the exponent divided by 3 in the bits (within ~6 %), two Halley steps (each cubes the relative
// error) and a Newton step, within 1e-15 of std::cbrt (tests/engine/test_first_return.cpp) at
// half its cost (glibc's cbrt calls frexp and scalbn). Elsewhere std::cbrt.
template <class Real>
inline Real cube_root(Real x) {
  const Real a = std::abs(x);
  if constexpr (std::is_same_v<Real, double>) {
    if (a >= 1e-300 && a <= 1e300) {
      std::uint64_t bits;
      std::memcpy(&bits, &a, sizeof a);
      bits = bits / 3 + 0x2A9F789300000000ULL;
      double t;
      std::memcpy(&t, &bits, sizeof t);
      for (int k = 0; k < 2; ++k) {
        const double t3 = t * t * t;
        t *= (t3 + 2 * a) / (2 * t3 + a);
      }
      t -= (t * t * t - a) / (3 * t * t);
      return std::copysign(t, x);
    }
  }
  return std::cbrt(x);
}

// cos and sin of phi = acos(a) / 3 for a in [-1, 1] (phi in [0, pi/3]) without libm: e^{i phi}
// is the cube root of z = a + i sqrt(1 - a^2) nearest the real axis, found by Halley's iteration
// w <- w (w^3 + 2 z) / (2 w^3 + z) (each step cubes the error) from cos phi ~ the parabola through
// a = -1, 0, 1 (within 0.08; after one step 6e-4, two 2.3e-10): three steps, within 5.6e-16 of
// libm's cos(acos(a) / 3) and sin (tests/engine/test_first_return.cpp).
// Why: the three-root guess is this function's only use of acos, cos and sin in a run, and their
// first calls fault in pages of libm, which cost more than the run of a small chain.
template <class Real>
inline void cos_sin_third_acos(Real a, Real& c, Real& s) {
  const Real zr = a, zi = std::sqrt(std::max(Real(0), (1 - a) * (1 + a)));
  Real wr = Real(0.86602540378443864676L) + a * (Real(0.25) - a * Real(0.11602540378443864676L));
  Real wi = std::sqrt(std::max(Real(0), (1 - wr) * (1 + wr)));
  for (int step = 0; step < 3; ++step) {
    const Real w2r = wr * wr - wi * wi, w2i = 2 * wr * wi;
    const Real w3r = w2r * wr - w2i * wi, w3i = w2r * wi + w2i * wr;
    const Real nr = w3r + 2 * zr, ni = w3i + 2 * zi;  // w^3 + 2 z
    const Real dr = 2 * w3r + zr, di = 2 * w3i + zi;  // 2 w^3 + z
    const Real inv = 1 / (dr * dr + di * di);
    const Real qr = (nr * dr + ni * di) * inv, qi = (ni * dr - nr * di) * inv;
    const Real r = wr * qr - wi * qi;
    wi = wr * qi + wi * qr;
    wr = r;
  }
  c = wr;
  s = wi;
}

// An upper bound of e^x for x >= 0 (a rounding scale's growth factor, ModalState::search_jet and
// model_jet), without libm: the series to x^3 / 6 and 1.25 x^4 / 24, an upper bound for x <= 1,
// on x / 2^k <= 1, squared k times: never below e^x over 0 <= x <= 700, a few % above it for
// x <= 30 (tests/engine/test_first_return.cpp). A homogeneous run needs no other libm function,
// and the first call of one faults in pages of libm.
template <class T>
inline T exp_upper(T x) {
  int halvings = 0;
  while (x > 1 && halvings < 64) {
    x *= T(0.5);
    ++halvings;
  }
  T e = 1 + x * (1 + x * (T(0.5) + x * (T(1) / 6 + x * (T(1.25) / 24))));
  while (halvings-- > 0) e *= e;
  return e;
}

// The smallest positive real root of c0 + c1 d + c2 d^2/2 - c3 d^3/6 in closed form (Cardano, or
// the trigonometric form for three real roots), or NaN. Only a first guess for
// first_positive_root, which checks it: near double roots or for tiny c3 it may be inaccurate.
template <class Real>
Real cubic_root_guess(Real c0, Real c1, Real c2, Real c3) {
  const Real nan = std::numeric_limits<Real>::quiet_NaN();
  Real best = nan;
  const auto take = [&](Real d) {
    if (d > 0 && std::isfinite(d) && !(d >= best)) best = d;
  };
  if (!(c3 > 0)) {  // at most a quadratic: c0 + c1 d + c2 d^2 / 2
    if (c2 == 0) {
      if (c1 < 0) take(-c0 / c1);
      return best;
    }
    const Real disc = c1 * c1 - 2 * c2 * c0;
    if (disc >= 0) {
      const Real q = -(c1 + std::copysign(std::sqrt(disc), c1));  // no cancellation
      if (q != 0) {
        take(2 * c0 / q);
        take(q / c2);
      }
    }
    return best;
  }
  // d^3 + a d^2 + b d + c = 0, then d = t - a/3 with t^3 + p t + q = 0.
  const Real a = -3 * c2 / c3, b = -6 * c1 / c3, c = -6 * c0 / c3;
  const Real p = b - a * a / 3, q = 2 * a * a * a / 27 - a * b / 3 + c, shift = -a / 3;
  const Real disc = q * q / 4 + p * p * p / 27;
  if (disc > 0) {
    const Real u = cube_root(-q / 2 - std::copysign(std::sqrt(disc), q));
    if (u != 0) take(u - p / (3 * u) + shift);
  } else if (p < 0) {
    const Real r = std::sqrt(-p / 3);
    const Real arg = std::clamp(3 * q / (2 * p) / r, Real(-1), Real(1));
    // The three roots 2 r cos(phi - 2 pi k / 3) + shift, from cos and sin of phi alone:
    // cos(phi -+ 2 pi / 3) = -cos(phi) / 2 +- (sqrt(3) / 2) sin(phi) (two cos calls fewer).
    Real cos_phi, sin_phi;  // of phi = acos(arg) / 3
    cos_sin_third_acos(arg, cos_phi, sin_phi);
    const Real half_root3 = Real(0.86602540378443864676L);
    take(2 * r * cos_phi + shift);
    take(2 * r * (-cos_phi / 2 + half_root3 * sin_phi) + shift);
    take(2 * r * (-cos_phi / 2 - half_root3 * sin_phi) + shift);
  } else {
    take(shift);  // p = q = 0: a triple root
  }
  return best;
}

// First positive root of c0 + c1 d + c2 d^2/2 - c3 d^3/6 with c0 > 0, c3 >= 0 (the certified
// lower bound above); +infinity if it has none. Returns a point where the cubic is still > 0,
// within 1e-12 (relative) of the root.
template <class Real>
Real first_positive_root(Real c0, Real c1, Real c2, Real c3) {
  const Real inf = std::numeric_limits<Real>::infinity();
  auto f = [&](Real d) { return c0 + d * (c1 + d * (c2 / 2 - c3 * d / 6)); };
  auto df = [&](Real d) { return c1 + d * (c2 - c3 * d / 2); };
  // Critical points: roots of c1 + c2 d - c3 d^2 / 2. Between them f is monotone.
  Real crit[2];
  int ncrit = 0;
  if (c3 > 0) {
    const Real disc = c2 * c2 + 2 * c3 * c1;
    if (disc > 0) {
      const Real root = std::sqrt(disc);
      crit[ncrit++] = (c2 - root) / c3;
      crit[ncrit++] = (c2 + root) / c3;
    }
  } else if (c2 != 0) {
    crit[ncrit++] = -c1 / c2;
  }
  // The guess. Moving in (c1 < 0) with the linear root x = c0 / |c1| where the curvature terms
  // change f by little (theta below), two Halley steps from x (each cubes the relative error,
  // ~theta^2 / 2 at x: 0.05 -> ~1e-9 -> ~1e-27) are closer than the closed form, whose last
  // step u - p / (3u) + shift cancels when the root is small against the cubic's own scale,
  // and cost a third of it (cbrt, sqrt and five divisions). Most steps of a search approach a
  // return this way: 2 of 3 at n = 1000.
  Real guess;
  const Real x_lin = c1 < 0 ? c0 / -c1 : Real(0);
  if (c1 < 0 && (std::abs(c2) + c3 * x_lin) * x_lin < Real(0.05) * -c1) {
    guess = x_lin;
    for (int step = 0; step < 2; ++step) {
      const Real fx = f(guess), d1 = df(guess), d2 = c2 - c3 * guess;
      guess -= 2 * fx * d1 / (2 * d1 * d1 - fx * d2);
    }
  } else {
    guess = cubic_root_guess(c0, c1, c2, c3);
  }
  Real lo = 0;
  for (int k = 0; k <= ncrit; ++k) {
    Real hi;
    if (k < ncrit) {
      if (crit[k] <= lo) continue;
      hi = crit[k];
      if (f(hi) > 0) {  // no sign change on this monotone piece
        lo = hi;
        continue;
      }
    } else {
      // Last piece is monotone to +infinity: find an end where f <= 0, or there is no root.
      const bool falls = c3 > 0 || (c3 == 0 && (c2 < 0 || (c2 == 0 && c1 < 0)));
      if (!falls) return inf;
      // Start from the cubic's own scale (where its c3 term alone would cancel c0), not from 0.
      const Real scale =
          c3 > 0 ? cube_root(6 * c0 / c3) : c0 / std::max(std::abs(c1), Real(1e-300));
      Real step = std::max({lo, scale, Real(1e-300)});
      hi = lo + step;
      while (f(hi) > 0) {
        step *= 2;
        hi = lo + step;
        if (!std::isfinite(hi)) return inf;
      }
    }
    // Safeguarded Newton on a monotone piece with f(lo) > 0 >= f(hi), keeping the positive side
    // (any lo is a safe step): Newton from the better end, bisection when it leaves the bracket
    // or creeps; done when the bracket, or a Newton step from lo (which lands at the root to
    // second order), is below 1e-12 of the step.
    Real flo = f(lo), fhi = f(hi);
    const auto narrow = [&](Real x, Real fx) {  // x inside the bracket replaces one of its ends
      if (fx > 0) {
        lo = x;
        flo = fx;
      } else {
        hi = x;
        fhi = fx;
      }
    };
    // The closed-form root narrows the bracket: two points 2e-13 either side of it usually end
    // the search at once. On this monotone piece any point with f > 0 is a safe step, so a poor
    // guess costs only the two evaluations.
    for (const Real x : {guess * (1 - Real(2e-13)), guess * (1 + Real(2e-13))}) {
      if (x > lo && x < hi) narrow(x, f(x));
    }
    for (int it = 0; it < 100 && hi - lo > Real(1e-12) * hi; ++it) {
      const Real before = hi - lo;
      const bool from_lo = flo < -fhi;
      Real next = from_lo ? lo - flo / df(lo) : hi - fhi / df(hi);
      const bool newton = next > lo && next < hi;
      if (!newton) next = lo + before / 2;
      if (next <= lo || next >= hi) break;
      const Real fnext = f(next);
      const bool converged = newton && from_lo && next - lo < Real(1e-12) * hi && fnext > 0;
      narrow(next, fnext);
      if (converged) break;
      if (hi - lo > before / 2) {  // Newton creeping from one side: bisect to shrink
        const Real mid = lo + (hi - lo) / 2;
        if (mid <= lo || mid >= hi) break;
        narrow(mid, f(mid));
      }
    }
    return lo;
  }
  return inf;
}

// The search. `jet_at(tau, accurate)` evaluates y_1 and derivatives at tau: a pass over the
// modes, or a certified Taylor model (modal_state.hpp) whose remainder comes in the jet's err_k.
// Steps use fast evaluations, and an impact is only declared from an accurate one (a scalar
// sin/cos pass or a model as accurate as one). `start` is the jet just after the impact at
// tau = 0 (y_1 ~ 0, y_1' = v > 0). Return::passes counts evaluations (max_passes caps them).
template <class Real, class JetAt>
Return<Real> first_return(JetAt&& jet_at, const Jet<Real>& start, const ReturnBounds<Real>& bounds,
                          std::size_t max_passes) {
  const Real eps = std::numeric_limits<Real>::epsilon() * static_cast<Real>(rounding_band);
  const Real third = bounds.third * (1 + eps) + std::numeric_limits<Real>::min();
  Return<Real> result;
  Real tau = 0;
  Jet<Real> jet = start;
  bool accurate = true;
  bool in_band = true;  // starts on the wall, leaving
  while (true) {
    const Real e0 = eps * jet.scale0 + jet.err0, e1 = eps * jet.scale1 + jet.err1,
               e2 = eps * jet.scale2 + jet.err2;
    Real floor_level;  // the step certifies y_1 > -floor_level
    if (jet.y <= 2 * e0) {
      // Within rounding of the wall: an impact if the local quadratic y + y' d + y'' d^2/2
      // reaches 0 while moving in; its slope there, -sqrt(y'^2 - 2 y y''), is the impact speed.
      if (jet.dy < 0) {
        Real delta = -1, speed = 0;
        if (jet.y <= 0) {
          delta = 0;
          speed = -jet.dy;
        } else {
          const Real disc = jet.dy * jet.dy - 2 * jet.y * jet.d2y;
          if (disc > 0) {
            speed = std::sqrt(disc);
            delta = 2 * jet.y / (-jet.dy + speed);
          }
        }
        // Trust the quadratic only where the neglected cubic term is below rounding (delta <=
        // cbrt(6 e0 / B_3), compared as cubes); farther out, a band step (certifying y_1 >
        // -2 eps_0) moves closer first.
        if (delta >= 0 && speed > 0 && third * (delta * delta * delta) <= 6 * e0) {
          if (!accurate) {  // decide again from the accurate jet at the same point
            jet = jet_at(tau, true);
            accurate = true;
            ++result.passes;
            continue;
          }
          result.outcome = ReturnOutcome::impact;
          result.tau = tau + delta;
          result.speed = speed;
          return result;
        }
      }
      if (!in_band) ++result.grazes;  // arrived from above, touched within rounding, no impulse
      in_band = true;
      floor_level = 2 * e0;
    } else {
      in_band = false;
      floor_level = 0;
    }
    const Real c0 = std::max(jet.y - e0 + floor_level, std::numeric_limits<Real>::min());
    const Real step = first_positive_root(c0, jet.dy - e1, jet.d2y - e2, third);
    if (!(tau + step < bounds.tau_end)) {
      result.outcome = ReturnOutcome::receded;
      result.tau = bounds.tau_end;
      return result;
    }
    if (result.passes >= max_passes) {
      result.outcome = ReturnOutcome::horizon;
      result.tau = tau;
      return result;
    }
    tau += step;
    // Where the step lands within the wall's rounding band (moving in, and the bounds' spread
    // beyond their constant part, 2 e1 d + e2 d^2 + third d^3 / 3, below e0), only an accurate jet
    // can decide there: ask for it at once rather than for a fast one and then, at the same point,
    // the accurate one (the same decision, one evaluation fewer per impact). Elsewhere a fast one.
    accurate = jet.dy < 0 && (2 * e1 + (e2 + third * step / 3) * step) * step <= e0;
    jet = jet_at(tau, accurate);
    ++result.passes;
  }
}

}  // namespace restitution::engine

#include "engine/sturm_laguerre.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/threads.hpp"
#include "restitution/errors.hpp"

namespace restitution::engine {
namespace {

// 32 shifts per sweep: the site loop is outer, the lanes inner, so each step of the recurrence is
// 32 independent divisions and FMAs (4 AVX-512 vectors), which hides the division latency that
// makes a single scalar sweep (LAPACK's dqds, dlar1v) several times slower per shift.
constexpr std::size_t kLanes = 32;
constexpr double kEps = DBL_EPSILON;
// A safety net only: bisection alone would need ~64 steps for the bits of a double plus ~11 for
// the geometric steps across its exponent range; Laguerre needs 2-5 (measured, homogeneous).
constexpr int kMaxEvaluations = 400;

// A pivot that rounds to (almost) zero is replaced by -pivmin, as in LAPACK's dlaneg: the count
// stays that of a nearby shift and nothing overflows to inf / inf.
template <class Real>
inline Real guarded(Real d, Real pivmin) {
  return std::fabs(d) < pivmin ? -pivmin : d;
}

// At each lane's shift x: gamma, gamma', gamma'', the count of negative pivots, and Laguerre's
// sums G = (log|det(T - x)|)' = sum_t D_t' / D_t = sum_j 1 / (x - lambda_j) and
// H = -G' = sum_j 1 / (x - lambda_j)^2, from the exact derivatives of the recurrence:
//   p' <- p' a b / D^2 - 1,   p'' <- (a b / D^2) (p'' - 2 p'^2 / D),   D' = p', D'' = p''.
// p' < 0 throughout (a sum of negative terms), so the derivative recurrence cannot cancel. G and
// H can: next to a small pivot D_t (x near an eigenvalue of a part of the chain) the terms of t
// and t + 1 are large and of opposite signs (H measured 2 % off at n = 10^5, once negative), so
// the search below checks every step it takes from them.
struct Evaluation {
  alignas(64) double gamma[kLanes], dgamma[kLanes], ddgamma[kLanes], count[kLanes], g[kLanes],
      h[kLanes];
};

void sweep(const PivotRecurrence& f, double pivmin, const double* x, Evaluation& e) {
  alignas(64) double p[kLanes], dp[kLanes], ddp[kLanes], g[kLanes], h[kLanes], neg[kLanes];
#pragma omp simd
  for (std::size_t l = 0; l < kLanes; ++l) {
    p[l] = f.start - x[l];
    dp[l] = -1.0;
    ddp[l] = g[l] = h[l] = neg[l] = 0.0;
  }
  const std::size_t m = f.a.size();
  const double* a = f.a.data();
  const double* b = f.b.data();
  for (std::size_t t = 0; t < m; ++t) {
    const double at = a[t], bt = b[t];
#pragma omp simd
    for (std::size_t l = 0; l < kLanes; ++l) {
      const double d = guarded(at + p[l], pivmin);
      neg[l] += d < 0.0 ? 1.0 : 0.0;
      const double r = 1.0 / d;
      const double q = dp[l] * r;
      g[l] += q;
      h[l] += q * q - ddp[l] * r;
      // p' a b / D^2 as (b / D)(a / D) from the same b / D that updates p: a product a b
      // rounded once would be off by the same relative error at every site of a uniform chain,
      // and that error would build up coherently in p' (measured: sum g^2 - 1 = 5.4e-13 at
      // n = 20000, k = 1.7; 3e-14 this way).
      const double br = bt * r;
      const double fr = br * (at * r);
      ddp[l] = fr * (ddp[l] - 2.0 * dp[l] * q);
      dp[l] = dp[l] * fr - 1.0;
      p[l] = p[l] * br - x[l];
    }
  }
#pragma omp simd
  for (std::size_t l = 0; l < kLanes; ++l) {
    const double d = guarded(f.end + p[l], pivmin);
    e.gamma[l] = d;
    e.dgamma[l] = dp[l];
    e.ddgamma[l] = ddp[l];
    e.count[l] = neg[l] + (d < 0.0 ? 1.0 : 0.0);
    const double q = dp[l] / d;
    e.g[l] = g[l] + q;
    e.h[l] = h[l] + q * q - ddp[l] / d;
  }
}

// One lane's search: eigenvalue index k of its block [k, end), kept in the bracket
// count(lo) <= k < count(hi), i.e. lambda_k in [lo, hi).
struct Lane {
  std::size_t k = 0, end = 0;
  double lo = 0.0, hi = 0.0, next_hi = 0.0, x = 0.0;
  double previous = -1.0;  // lambda_{k-1} of this lane (-1: none yet)
  int evaluations = 0;
  bool active() const noexcept { return k < end; }
};

// Bisection that halves the number of binary digits of hi / lo when it is large (geometric
// mean), so the smallest eigenvalues (relative accuracy needed) are reached in O(log log) steps.
double bisect(double lo, double hi) {
  if (lo <= 0.0) return hi / 64.0;
  if (hi > 4.0 * lo) return std::sqrt(lo) * std::sqrt(hi);
  return lo + 0.5 * (hi - lo);
}

// The weight e_j[r]^2 from gamma and its derivatives at a shift x near lambda_j. The plain
// -1 / gamma'(x) is off by ~2 R (lambda_j - x) / e_j[r]^2 with R = sum_{i != j} e_i[r]^2 /
// (lambda_i - lambda_j) = O(1) summed over all modes: at the top of a long chain, where e_j[r]^2
// ~ n^-3, one ulp of lambda_j is then a relative error ~1 at n = 10^5. Fitting the pole instead,
// F = 1 / gamma = w / (lambda_j - x) + R(x) with R' and R'' dropped (their terms are
// O(n (lambda_j - x)^2 / w)), F' and F'' give u = lambda_j - x = 2 F' / F'' and
// w = F' u^2 = -4 gamma'^3 / (2 gamma'^2 - gamma gamma'')^2, exact as gamma -> 0.
//
// The fit is valid only where the pole dominates F at x: then c = |w gamma' + 1| (the size of the
// correction, = |R u| / w) is small and the fitted u is within rounding of zero (x is within a few
// ulps of lambda_j). A mode localised far from index r has a weight so small (1e-128 seen at
// n = 60) that F is smooth there, and its 2 F' / F'' is the distance to a fake pole made by the
// other modes, not an ulp: such a mode is left to the caller (status kUnresolved). Where c is not
// small the double sweep's own rounding limits the weight (measured on the homogeneous chain at
// n = 10^5: error ~1e-7 c, 2e-9 for the top mode), and the mode is swept once more in long double.
enum Status : unsigned char { kDouble, kLongDouble, kUnresolved };
constexpr double kLongDoubleThreshold = 1e-6;
constexpr double kPoleFitValid = 0.1;
constexpr double kPoleOffsetUlps = 32.0;

template <class Real>
struct PoleFit {
  Real weight, correction, offset;  // w, c, |u| / |x|
};

template <class Real>
PoleFit<Real> pole_fit(Real gamma, Real dgamma, Real ddgamma, Real x) {
  const Real den = 2 * dgamma * dgamma - gamma * ddgamma;
  const Real w = -4 * dgamma * dgamma * dgamma / (den * den);
  const Real u = -2 * dgamma * gamma / den;
  using std::abs;
  return {w, abs(w * dgamma + 1), abs(u) / abs(x)};
}

template <class Real>
bool pole_fit_valid(const PoleFit<Real>& p, double eps) {
  return p.correction < kPoleFitValid && p.offset <= kPoleOffsetUlps * eps;
}

PoleFit<long double> long_double_fit(const PivotRecurrence& f, long double pivmin, double shift) {
  const long double x = shift;
  long double p = f.start - x, dp = -1.0L, ddp = 0.0L;
  for (std::size_t t = 0; t < f.a.size(); ++t) {
    const long double d = guarded(f.a[t] + p, pivmin);
    const long double r = 1.0L / d, br = f.b[t] * r;
    const long double fr = br * (f.a[t] * r);
    ddp = fr * (ddp - 2.0L * dp * dp * r);
    dp = dp * fr - 1.0L;
    p = p * br - x;
  }
  const long double d = guarded(f.end + p, pivmin);
  return pole_fit(d, dp, ddp, x);
}

// Weights of the modes the pole fit cannot give (a tiny component at the end index), from the
// eigenvector itself as in MRRR's twisted factorisation (LAPACK's dlar1v), L modes per sweep.
// The sweep back from the end index is the same recurrence with a and b exchanged and the order
// reversed (the other qd transform): q_0 = end - x, D'_u = b_{m-1-u} + q_u,
// q_{u+1} = q_u a_{m-1-u} / D'_u - x, q_u sitting at position m - u. At each position t the
// twisted pivot is gamma_t = p_t + q_t + x; at the twist r where |gamma_t| is least, the
// eigenvector z (z_r = 1) has
//  - on the far side, z_t / z_{t+1} = sqrt(a_t b_t) / D_t and -p'_r = sum_{t <= r} z_t^2;
//  - on the near side, z grows from the end to r by |D'_u| / sqrt(a b) per site, and -q'_r is
//    the near side's sum of squares,
// so e_j[end]^2 = (z_end / z_r)^2 / (-p'_r - q'_r - 1). Both are products of relatively accurate
// pivots, so tiny components keep their digits; z_r / z_end is carried as mantissa and power of
// two (it reaches e^5000 in cushioned chains). Three sweeps: back (storing q), forward (finding
// r), back again to r. The stored q cost L doubles per site and thread, so the lane count L
// (which hides the division latency) is 32 up to 10^5 sites and 8 beyond.
template <std::size_t L>
void twisted_components(const PivotRecurrence& f, double pivmin, const std::vector<double>& lambda,
                        const std::vector<std::size_t>& which, std::vector<double>& component,
                        const RootsProgress& progress) {
  if (which.empty()) return;
  const std::size_t m = f.a.size();
  std::vector<double> inv_root_ab(m);
  for (std::size_t t = 0; t < m; ++t) inv_root_ab[t] = 1.0 / std::sqrt(f.a[t] * f.b[t]);
  const double* a = f.a.data();
  const double* b = f.b.data();
  const std::size_t groups = (which.size() + L - 1) / L;
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
#pragma omp parallel num_threads(loop_threads())
  {
    std::vector<double> stored((m + 1) * L);  // q at every position, per lane
#pragma omp for schedule(dynamic, 1)
    for (std::size_t group = 0; group < groups; ++group) {
      if (cancelled.load(std::memory_order_relaxed)) continue;
      alignas(64) double x[L], p[L], norm[L], best[L], twist[L], far[L], near[L], rho[L], power[L];
      for (std::size_t l = 0; l < L; ++l)
        x[l] = lambda[which[std::min(group * L + l, which.size() - 1)]];
        // Back from the end index, storing q_t.
#pragma omp simd
      for (std::size_t l = 0; l < L; ++l) p[l] = f.end - x[l];
      for (std::size_t u = 0; u < m; ++u) {
        const std::size_t t = m - 1 - u;
        const double at = a[t], bt = b[t];
        double* q = &stored[(t + 1) * L];
#pragma omp simd
        for (std::size_t l = 0; l < L; ++l) {
          q[l] = p[l];
          const double d = guarded(bt + p[l], pivmin);
          p[l] = p[l] * (at / d) - x[l];
        }
      }
#pragma omp simd
      for (std::size_t l = 0; l < L; ++l) stored[l] = p[l];
        // Toward the end index: the twist and the far side's norm there.
#pragma omp simd
      for (std::size_t l = 0; l < L; ++l) {
        p[l] = f.start - x[l];
        norm[l] = 1.0;
        best[l] = INFINITY;
        twist[l] = far[l] = 0.0;
      }
      for (std::size_t t = 0; t <= m; ++t) {
        const double* q = &stored[t * L];
        const double tt = static_cast<double>(t);
        const double at = t < m ? a[t] : 0.0, bt = t < m ? b[t] : 0.0;
#pragma omp simd
        for (std::size_t l = 0; l < L; ++l) {
          const double gamma = std::abs(p[l] + q[l] + x[l]);
          const bool smaller = gamma < best[l];
          best[l] = smaller ? gamma : best[l];
          twist[l] = smaller ? tt : twist[l];
          far[l] = smaller ? norm[l] : far[l];
          const double d = guarded(at + p[l], pivmin);
          const double r = 1.0 / d, br = bt * r;
          norm[l] = 1.0 + norm[l] * (br * (at * r));
          p[l] = p[l] * br - x[l];
        }
      }
      // Back again to the twist: the near side's norm and z_r / z_end.
      double deepest = 0.0;
      for (std::size_t l = 0; l < L; ++l)
        deepest = std::max(deepest, static_cast<double>(m) - twist[l]);
#pragma omp simd
      for (std::size_t l = 0; l < L; ++l) {
        p[l] = f.end - x[l];
        norm[l] = rho[l] = 1.0;
        power[l] = near[l] = 0.0;
      }
      double rho_r[L], power_r[L];
      for (std::size_t l = 0; l < L; ++l) rho_r[l] = 1.0, power_r[l] = 0.0;
      const std::size_t steps = static_cast<std::size_t>(deepest);
      for (std::size_t u = 0; u <= steps; ++u) {
        const double position = static_cast<double>(m - u);
        const std::size_t t = m - 1 - std::min(u, m - 1);
        const double at = a[t], bt = b[t], inv = inv_root_ab[t];
#pragma omp simd
        for (std::size_t l = 0; l < L; ++l) {
          const bool here = twist[l] == position;
          near[l] = here ? norm[l] : near[l];
          rho_r[l] = here ? rho[l] : rho_r[l];
          power_r[l] = here ? power[l] : power_r[l];
          const double d = guarded(bt + p[l], pivmin);
          const double r = 1.0 / d, ar = at * r;
          norm[l] = 1.0 + norm[l] * (ar * (bt * r));
          double g = rho[l] * std::abs(d) * inv;
          const bool big = g > 0x1p400, small = g < 0x1p-400;
          g = big ? g * 0x1p-400 : small ? g * 0x1p400 : g;
          power[l] += big ? 400.0 : small ? -400.0 : 0.0;
          rho[l] = g;
          p[l] = p[l] * ar - x[l];
        }
      }
      for (std::size_t l = 0; l < L; ++l) {
        const std::size_t i = group * L + l;
        if (i >= which.size()) break;
        // |e_j[end]| itself, not its square: it can be below DBL_MIN^(1/2) (1e-206 seen at
        // n = 2000) and still representable.
        const double total = far[l] + near[l] - 1.0;
        component[which[i]] =
            std::ldexp(1.0 / (rho_r[l] * std::sqrt(total)), -static_cast<int>(power_r[l]));
      }
      const std::size_t finished = done.fetch_add(L, std::memory_order_relaxed) + L;
      if (progress && omp_get_thread_num() == 0 &&
          !progress("tiny g_j", std::min(finished, which.size()), which.size()))
        cancelled.store(true, std::memory_order_relaxed);
    }
  }
  if (cancelled.load()) throw Interrupted("spectrum");
}

}  // namespace

TridiagonalRoots tridiagonal_roots(const PivotRecurrence& f, std::size_t first,
                                   const RootsProgress& progress) {
  const std::size_t n = f.size(), m = f.a.size();
  TridiagonalRoots out;
  out.lambda.assign(n, 0.0);
  out.component.assign(n, 0.0);
  if (first >= n) return out;
  double trace = f.start + f.end, max_ab = 0.0;
  for (std::size_t t = 0; t < m; ++t) {
    trace += f.a[t] + f.b[t];
    max_ab = std::max(max_ab, f.a[t] * f.b[t]);
  }
  // All eigenvalues are >= 0 (T is a Gram matrix) and <= trace(T) = start + end + sum (a + b).
  const double top = trace * (1.0 + 4.0 * kEps) + DBL_MIN;
  const double pivmin = DBL_MIN * std::max(1.0, max_ab);
  const double dimension = static_cast<double>(n);

  // Fixed blocks of consecutive indices, one per lane, independent of the thread count: each
  // eigenvalue's iterates (and so its bits) depend only on its block, so the result is the same
  // on any number of threads. Within a block each search starts from the linear extrapolation of
  // the two eigenvalues before it, within a fraction of a spacing where the spectrum is smooth.
  const std::size_t wanted = n - first;
  const std::size_t blocks = std::min<std::size_t>(8 * kLanes, (wanted + 15) / 16);
  const std::size_t groups = (blocks + kLanes - 1) / kLanes;
  const std::size_t per_block = (wanted + blocks - 1) / blocks;
  std::vector<double> last_x(n, 0.0), weight(n, 0.0);  // the last shift, e_j[r]^2 there
  std::vector<Status> status(n, kDouble);
  std::atomic<std::size_t> found{0};
  std::atomic<bool> stuck{false};
  std::atomic<bool> cancelled{false};

#pragma omp parallel for schedule(dynamic, 1) num_threads(loop_threads())
  for (std::size_t group = 0; group < groups; ++group) {
    if (cancelled.load(std::memory_order_relaxed)) continue;
    Lane lanes[kLanes];
    alignas(64) double x[kLanes];
    Evaluation e;
    for (std::size_t l = 0; l < kLanes; ++l) {
      const std::size_t block = group * kLanes + l;
      Lane& lane = lanes[l];
      lane.k = std::min(n, first + block * per_block);
      lane.end = std::min(n, lane.k + per_block);
      lane.lo = 0.0;
      lane.hi = lane.next_hi = top;
      lane.x = bisect(lane.lo, lane.hi);
    }
    for (;;) {
      bool any = false;
      for (std::size_t l = 0; l < kLanes; ++l) {
        any = any || lanes[l].active();
        x[l] = lanes[l].active() ? lanes[l].x : 0.5 * top;  // idle lanes: a harmless shift
      }
      if (!any) break;
      sweep(f, pivmin, x, e);
      if (progress && omp_get_thread_num() == 0 &&
          !progress("eigenvalues", found.load(std::memory_order_relaxed), wanted))
        cancelled.store(true, std::memory_order_relaxed);
      if (cancelled.load(std::memory_order_relaxed)) break;
      for (std::size_t l = 0; l < kLanes; ++l) {
        Lane& lane = lanes[l];
        if (!lane.active()) continue;
        const double xl = lane.x;
        const double c = e.count[l], k = static_cast<double>(lane.k);
        ++lane.evaluations;
        if (c <= k) {
          lane.lo = std::max(lane.lo, xl);
        } else {
          lane.hi = std::min(lane.hi, xl);
          if (c >= k + 2.0) lane.next_hi = std::min(lane.next_hi, xl);
        }
        // Laguerre's step toward lambda_k, whose side the count tells: c == k means x is below
        // it with no eigenvalue in between, c == k + 1 above it. For a polynomial with real
        // roots the step lands between x and the adjacent root on that side, never beyond, and
        // converges cubically. Because G and H can be inaccurate (above), a step is taken only
        // if it stays in the bracket (or within rounding of its end on lambda_k's side), and a
        // tiny step is convergence only if G has lambda_k's sign (G ~ 1 / (x - lambda_k) when
        // lambda_k is nearest): just above lambda_{k-1} the upward steps are tiny too, but G > 0
        // there. Anything else falls back to bisection.
        const bool below = c == k, above = c == k + 1.0;
        double y = NAN;
        bool done = false;
        double root = 0.0;
        if (below || above) {
          const double G = e.g[l], H = e.h[l], spread = dimension * H - G * G;
          if (spread >= 0.0) {
            const double disc = std::sqrt((dimension - 1.0) * spread);
            y = xl - dimension / (below ? G - disc : G + disc);
          }
          const double slack = 4.0 * kEps * (below ? lane.hi : lane.lo);
          if (below && y >= lane.hi && y <= lane.hi + slack) y = lane.hi - 0.5 * slack;
          if (above && y <= lane.lo && y >= lane.lo - slack) y = lane.lo + 0.5 * slack;
          const bool nearest = below ? G < 0.0 : G > 0.0;
          if (std::abs(y - xl) <= 4.0 * kEps * xl) {
            done = nearest;
            root = y;
            if (!nearest) y = NAN;
          } else if (!(y > lane.lo && y < lane.hi) || (below ? y < xl : y > xl)) {
            y = NAN;
          }
        }
        if (!done && lane.hi - lane.lo <= 4.0 * kEps * lane.hi) {
          done = true;  // a cluster narrower than rounding: its members share a value
          root = lane.lo + 0.5 * (lane.hi - lane.lo);
        }
        if (!done && lane.evaluations >= kMaxEvaluations) {
          stuck.store(true, std::memory_order_relaxed);  // never seen; reported, not guessed
          done = true;
          root = lane.lo + 0.5 * (lane.hi - lane.lo);
        }
        if (!done) {
          lane.x = std::isfinite(y) ? y : bisect(lane.lo, lane.hi);
          continue;
        }
        out.lambda[lane.k] = root;
        found.fetch_add(1, std::memory_order_relaxed);
        const PoleFit<double> fit = pole_fit(e.gamma[l], e.dgamma[l], e.ddgamma[l], xl);
        weight[lane.k] = fit.weight;
        status[lane.k] = !pole_fit_valid(fit, kEps)              ? kUnresolved
                         : fit.correction < kLongDoubleThreshold ? kDouble
                                                                 : kLongDouble;
        last_x[lane.k] = xl;
        const double step = lane.previous >= 0.0 ? root - lane.previous : -1.0;
        lane.previous = root;
        ++lane.k;
        lane.evaluations = 0;
        lane.lo = root;
        lane.hi = lane.next_hi;
        lane.next_hi = top;
        const double guess = root + step;
        lane.x = step > 0.0 && guess < lane.hi ? guess : bisect(lane.lo, lane.hi);
      }
    }
  }
  if (cancelled.load()) throw Interrupted("spectrum");
  if (stuck.load()) {
    throw std::runtime_error("spectrum: an eigenvalue search did not converge in " +
                             std::to_string(kMaxEvaluations) + " sweeps");
  }
  for (std::size_t j = first; j < n; ++j)
    if (status[j] == kLongDouble) out.long_double.push_back(j);
#pragma omp parallel for schedule(dynamic, 1) num_threads(loop_threads())
  for (std::size_t i = 0; i < out.long_double.size(); ++i) {
    const std::size_t j = out.long_double[i];
    const PoleFit<long double> fit = long_double_fit(f, pivmin, last_x[j]);
    weight[j] = static_cast<double>(fit.weight);
    if (!pole_fit_valid(fit, kEps)) status[j] = kUnresolved;
  }
  for (std::size_t j = first; j < n; ++j)
    if (status[j] == kUnresolved) out.twisted.push_back(j);
  for (std::size_t j = first; j < n; ++j) out.component[j] = std::sqrt(weight[j]);
  if (n <= 100000)
    twisted_components<32>(f, pivmin, out.lambda, out.twisted, out.component, progress);
  else
    twisted_components<8>(f, pivmin, out.lambda, out.twisted, out.component, progress);
  return out;
}

}  // namespace restitution::engine

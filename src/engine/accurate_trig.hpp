#pragma once
// cos and sin to about twice working precision, without libm: the anchor's phases, the accurate
// pass's phases and the closed-form spectrum use them.
//   cos_sin_long  long double (x87), 0 <= x < 2^24 pi/2
//   DD<T>         double-double arithmetic on error-free transformations (T: double or a SIMD
//                 vector of doubles), used by cos_sin_dd and by the head's impulse (mode_sums.hpp)
//   cos_sin_dd    double-double cos and sin of x = w tb (or of a double-double x), in SIMD lanes
#include <array>
#include <cmath>
#include <numbers>
#include <type_traits>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace restitution::engine {

// 1 / (k (k - 1)) for the long-double sine and cosine series (x87 divisions are slow).
inline constexpr std::array<long double, 26> series_reciprocals = [] {
  std::array<long double, 26> r{};
  for (int k = 2; k < 26; ++k) r[k] = 1.0L / (static_cast<long double>(k) * (k - 1));
  return r;
}();

// cos x and sin x / x by Horner in x^2 to degree `cos_degree` (even) and cos_degree + 1.
inline void cos_sinc_series(long double x2, int cos_degree, long double& c, long double& s) {
  c = 1;
  s = 1;
  for (int k = cos_degree; k >= 2; k -= 2) c = 1 - x2 * series_reciprocals[k] * c;
  for (int k = cos_degree + 1; k >= 3; k -= 2) s = 1 - x2 * series_reciprocals[k] * s;
}

// cos x, sin x in long double for 0 <= x < 2^24 pi/2: x = k pi/2 + r with pi/2 in three parts
// (k times each of the first two is exact), then the series of degree 22/23 on |r| <= pi/4
// (truncation below (pi/4)^24 / 24! = 5e-27). glibc's cosl and sinl send every argument beyond
// ~pi/4 through the general Payne-Hanek reduction, several times slower, and the anchor pass
// takes two per mode. Accurate to a few ulps of long double, as the argument x itself is.
inline void cos_sin_long(long double x, long double& c, long double& s) {
  constexpr long double half_pi_1 = 0xc90fdaa221p-39L, half_pi_2 = 0xd18469898dp-80L,
                        half_pi_3 = -0xeba3f91f1976b7eep-146L;
  // k in double (rounding to the nearest integer in x87 goes through a library call that
  // switches the control word): a k off by one near a half-way case leaves |r| a hair above
  // pi/4, where the series is as accurate. k < 2^24 is exact in either type.
  const long double k = std::nearbyint(static_cast<double>(x) * (2 / std::numbers::pi));
  const long double r = ((x - k * half_pi_1) - k * half_pi_2) - k * half_pi_3;
  long double cr, sr;
  cos_sinc_series(r * r, 22, cr, sr);
  sr *= r;
  switch (static_cast<long long>(k) & 3) {  // e^{i k pi/2}: exact quarter turns
    case 0:
      c = cr;
      s = sr;
      break;
    case 1:
      c = -sr;
      s = cr;
      break;
    case 2:
      c = -cr;
      s = -sr;
      break;
    default:
      c = sr;
      s = -cr;
      break;
  }
}

// ---- double-double arithmetic (the anchor's phases, the head's impulse) ----
// Pairs hi + lo of doubles, |lo| <= ulp(hi) / 2, built on error-free transformations: with a
// fused multiply-add a b = p + e exactly, and a + b = s + e exactly. T: double or Vec8 (the
// vector type is declared below; these are templates, instantiated only where used).
template <class T>
struct DD {
  T hi, lo;
};
template <class T>
[[gnu::always_inline]] inline T fms(T a, T b, T c) {  // a b - c with one rounding
  if constexpr (std::is_same_v<T, double>) {
    return std::fma(a, b, -c);
  } else {
#if defined(__AVX512F__)
    return reinterpret_cast<T>(_mm512_fmsub_pd(
        reinterpret_cast<__m512d>(a), reinterpret_cast<__m512d>(b), reinterpret_cast<__m512d>(c)));
#else
    T r;
    for (int k = 0; k < 8; ++k) r[k] = std::fma(a[k], b[k], -c[k]);
    return r;
#endif
  }
}
template <class T>
[[gnu::always_inline]] inline DD<T> quick_sum(T a, T b) {  // |a| >= |b|
  const T s = a + b;
  return {s, b - (s - a)};
}
template <class T>
[[gnu::always_inline]] inline DD<T> exact_product(T a, T b) {
  const T p = a * b;
  return {p, fms(a, b, p)};
}
template <class T>
[[gnu::always_inline]] inline DD<T> operator*(DD<T> a, DD<T> b) {  // a.lo b.lo dropped
  const DD<T> p = exact_product(a.hi, b.hi);
  return quick_sum(p.hi, p.lo + (a.hi * b.lo + a.lo * b.hi));
}
template <class T>
[[gnu::always_inline]] inline DD<T> operator+(DD<T> a, DD<T> b) {
  const T s = a.hi + b.hi, bb = s - a.hi;
  const T e = (a.hi - (s - bb)) + (b.hi - bb);  // a.hi + b.hi = s + e exactly
  return quick_sum(s, e + (a.lo + b.lo));
}
template <class T>
[[gnu::always_inline]] inline DD<T> operator-(DD<T> a) {
  return {-a.hi, -a.lo};
}
template <class T>
[[gnu::always_inline]] inline DD<T> operator-(DD<T> a, DD<T> b) {
  return a + (-b);
}

// cos and sin of x = w tb (w, tb doubles, 0 <= x < 2^24) as hi + lo pairs, to ~1e-21 absolute:
// what cos_sin_long gives (a few 1e-20), in 8 SIMD lanes instead of the x87's one. The steps:
// x = xh + xl exactly (two_prod); k = nearest integer to x / (pi/2); r = x - k pi/2 with pi/2 in
// three parts (the first two of 29 bits, so k times each is exact for k < 2^24, and xh - k p1 is
// exact by Sterbenz), as a pair rh + rl; then cos r = 1 + u (-1/2 + u (1/24 + u (-1/720 + u
// q_c))), u = r^2, sin r = r (1 + u (-1/6 + u (1/120 + u (-1/5040 + u q_s)))), where the tails
// q_c, q_s (terms r^8 .. r^22 and r^9 .. r^23, below 2.5e-5 u^4, truncation 5e-27) are summed
// in double and the four outer steps in double-double; the quarter turns k pi/2 are exact.
// The argument may also be given as a double-double x = x.hi + x.lo (|x.lo| <= ulp(x.hi) / 2,
// 0 <= x < 2^24), as the closed-form spectrum does.
[[gnu::always_inline]] inline void cos_sin_dd(DD<double> x, double& ch, double& cl, double& sh,
                                              double& sl) {
  using D = DD<double>;
  constexpr double p1 = 0x1.921fb54000000p+0, p2 = 0x1.10b4611000000p-30,
                   p3 = 0x1.4c4c6628b80dcp-59;
  constexpr double round_shift = 0x1.8p52;  // adding and subtracting it rounds to an integer
  const double k = (x.hi * 0x1.45f306dc9c883p-1 + round_shift) - round_shift;  // x * 2/pi
  const D r = D{x.hi - k * p1, 0.0} + D{-(k * p2), x.lo - k * p3};
  const D u = r * r;
  // Tails in double: sum_{k>=4} (-1)^k u^(k-4) / (2k)! and / (2k+1)!, k = 4..11.
  constexpr std::array<double, 8> cos_tail{
      0x1.a01a01a01a01ap-16, -0x1.27e4fb7789f5cp-22, 0x1.1eed8eff8d898p-29, -0x1.93974a8c07c9dp-37,
      0x1.ae7f3e733b81fp-45, -0x1.6827863b97d97p-53, 0x1.e542ba4020225p-62, -0x1.0ce396db7f853p-70};
  constexpr std::array<double, 8> sin_tail{
      0x1.71de3a556c734p-19, -0x1.ae64567f544e4p-26, 0x1.6124613a86d09p-33, -0x1.ae7f3e733b81fp-41,
      0x1.952c77030ad4ap-49, -0x1.2f49b46814157p-57, 0x1.71b8ef6dcf572p-66, -0x1.761b41316381ap-75};
  const auto horner = [](double v, const std::array<double, 8>& c) {
    double acc = c[7];
    for (int i = 6; i >= 0; --i) acc = c[i] + v * acc;
    return acc;
  };
  // The outer steps in double-double, on the exact coefficients +-1/k! as pairs.
  D a = u * D{horner(u.hi, cos_tail), 0.0} + D{-0x1.6c16c16c16c17p-10, 0x1.f49f49f49f49fp-65};
  a = u * a + D{0x1.5555555555555p-5, 0x1.5555555555555p-59};
  a = u * a + D{-0.5, 0.0};
  const D cosine = u * a + D{1.0, 0.0};
  D b = u * D{horner(u.hi, sin_tail), 0.0} + D{-0x1.a01a01a01a01ap-13, -0x1.a01a01a01a01ap-73};
  b = u * b + D{0x1.1111111111111p-7, 0x1.1111111111111p-63};
  b = u * b + D{-0x1.5555555555555p-3, -0x1.5555555555555p-57};
  b = u * b + D{1.0, 0.0};
  const D sine = r * b;
  const double cosh_ = cosine.hi, cosl_ = cosine.lo, sinh_ = sine.hi, sinl_ = sine.lo;
  // e^{i k pi/2}: quarter turns, exact.
  // Selected by weights 0 and 1 (exact: 1 a + 0 b = a), all in double arithmetic: gcc 12 did not
  // vectorise this loop with the selects written as conditionals on doubles, and an integer
  // version came out of its vectoriser with lanes 8-15 of sin taking lanes 0-7's values.
  // q = k mod 4; cos takes the signs +, -, -, + and sin +, +, -, - over q = 0..3.
  // floor(m / 4) and floor(m / 2) of small integers m >= 0 as round(m / 4 - 3/8), round(m / 2 -
  // 1/4): the rounding shift again (std::floor kept gcc from vectorising).
  const auto round = [](double v) { return (v + round_shift) - round_shift; };
  const double q = k - 4 * round(k * 0.25 - 0.375);
  const double q1 = q + 1 - 4 * round((q + 1) * 0.25 - 0.375);  // (q + 1) mod 4
  const double half = round(q * 0.5 - 0.25);                    // floor(q / 2)
  const double odd = q - 2 * half, even = 1 - odd;
  const double sign_c = 1 - 2 * round(q1 * 0.5 - 0.25);
  const double sign_s = 1 - 2 * half;
  ch = sign_c * (odd * sinh_ + even * cosh_);
  cl = sign_c * (odd * sinl_ + even * cosl_);
  sh = sign_s * (odd * cosh_ + even * sinh_);
  sl = sign_s * (odd * cosl_ + even * sinl_);
}

[[gnu::always_inline]] inline void cos_sin_dd(double w, double tb, double& ch, double& cl,
                                              double& sh, double& sl) {
  cos_sin_dd(exact_product(w, tb), ch, cl, sh, sl);
}

}  // namespace restitution::engine

#pragma once
// SIMD primitives of the fused pass (fast_pass.hpp, head.hpp): 8-lane GCC vector types, loads,
// stores and lane sums in a fixed order.
//
// gcc keeps `omp simd` reduction variables in stack arrays when a loop has many of them (the
// kick loop has 15), so the double kick loop is written with GCC vector types instead: 8 lanes
// (one AVX-512 register, two AVX2 ones), each lane a fixed subsequence of the block, the lanes
// summed pairwise in a fixed order at the end. The arithmetic per mode is the scalar path's.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <algorithm>
#include <type_traits>

namespace restitution::engine {

inline constexpr std::size_t vec_lanes = 8;  // doubles per SIMD vector in the explicit loops

using Vec8 = double __attribute__((vector_size(64)));
using Vec8f = float __attribute__((vector_size(32)));

// (Templates, so that translation units built without AVX-512, which include this header but use
// no vector code, emit none of it: a Vec8 in a function signature changes the ABI there.)
template <class T>  // double or float
inline Vec8 load8(const T* p) {
  if constexpr (std::is_same_v<T, float>) {
#if defined(__AVX512F__)
    // One vcvtps2pd zmm: gcc splits __builtin_convertvector into two ymm halves and an insert
    // (four instructions per load, a tenth of the fused pass's arithmetic).
    return reinterpret_cast<Vec8>(_mm512_maskz_cvtps_pd(0xff, _mm256_loadu_ps(p)));
#else
    Vec8f v;
    std::memcpy(&v, p, sizeof v);
    return __builtin_convertvector(v, Vec8);
#endif
  } else {
    Vec8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
}
template <class V>
inline void store8(double* p, V v) {
  std::memcpy(p, &v, sizeof v);
}
template <class V>
inline double lane_sum(V v) {  // pairwise, fixed order
  return ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
}
// The lane sums of 8 vectors at once: lane i of the result is v[i]'s, added in the fixed order
// ((x0 + x4) + (x2 + x6)) + ((x1 + x5) + (x3 + x7)), by three levels of two shuffles and one
// add (21 instructions for all 8; lane_sum takes ~14 for one). The fused pass ends each block
// of 256 modes with 23 sums: one at a time they were ~10 % of its instructions.
// Lanes i0..i7 of the concatenation a:b (GCC's __builtin_shuffle; clang, which builds the
// fuzzers, spells it __builtin_shufflevector).
#if defined(__clang__)
#define RESTITUTION_SHUFFLE8(a, b, i0, i1, i2, i3, i4, i5, i6, i7) \
  __builtin_shufflevector(a, b, i0, i1, i2, i3, i4, i5, i6, i7)
#else
using ShuffleIndex = long long __attribute__((vector_size(64)));
#define RESTITUTION_SHUFFLE8(a, b, i0, i1, i2, i3, i4, i5, i6, i7) \
  __builtin_shuffle(a, b, ShuffleIndex{i0, i1, i2, i3, i4, i5, i6, i7})
#endif
template <class V>  // (the result by reference: a 64-byte vector returned by value would change
                    // the ABI of translation units built without AVX-512 that include this)
[[gnu::always_inline]] inline void lane_sums8(const std::array<V, 8>& v, V& sums) {
  std::array<V, 4> s;
  for (int i = 0; i < 4; ++i) {  // halves: [a0+a4 .. a3+a7, b0+b4 .. b3+b7]
    const V a = v[2 * i], b = v[2 * i + 1];
    s[i] = RESTITUTION_SHUFFLE8(a, b, 0, 1, 2, 3, 8, 9, 10, 11) +
           RESTITUTION_SHUFFLE8(a, b, 4, 5, 6, 7, 12, 13, 14, 15);
  }
  std::array<V, 2> t;
  for (int i = 0; i < 2; ++i) {  // quarters: pairs of lanes, four vectors' worth
    const V a = s[2 * i], b = s[2 * i + 1];
    t[i] = RESTITUTION_SHUFFLE8(a, b, 0, 1, 4, 5, 8, 9, 12, 13) +
           RESTITUTION_SHUFFLE8(a, b, 2, 3, 6, 7, 10, 11, 14, 15);
  }
  sums = RESTITUTION_SHUFFLE8(t[0], t[1], 0, 2, 4, 6, 8, 10, 12, 14) +
         RESTITUTION_SHUFFLE8(t[0], t[1], 1, 3, 5, 7, 9, 11, 13, 15);
}
template <class T>
inline T abs_of(T x) {
  // For vectors, clear the sign bits: one `and` (a compare and blend cost three instructions).
  if constexpr (std::is_same_v<T, Vec8>) {
    using Bits = long long __attribute__((vector_size(64)));
    return reinterpret_cast<Vec8>(reinterpret_cast<Bits>(x) & 0x7fffffffffffffffLL);
  } else {
    return std::abs(x);
  }
}
template <class T>
inline T max_of(T a, T b) {
  if constexpr (std::is_same_v<T, Vec8>)
    return a > b ? a : b;
  else
    return std::max(a, b);
}
template <class T>
inline T min_of(T a, T b) {
  if constexpr (std::is_same_v<T, Vec8>)
    return a < b ? a : b;
  else
    return std::min(a, b);
}

}  // namespace restitution::engine

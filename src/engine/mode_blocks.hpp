#pragma once
// The per-mode arrays every pass streams, and the fixed-order sum over blocks of modes.
//
// Summation order is fixed: blocks of `mode_block` modes, each summed in order (SIMD lanes for
// double), block sums combined pairwise. Blocks run on OpenMP threads for large n, but neither a
// block's sum nor the pairwise combination depends on which thread ran what, so results are
// bit-identical for any thread count; the rounding error of each sum is at most
// ~(mode_block + log2(blocks) + sin/cos ulps) eps * sum|terms|, inside the band that
// first_return.hpp allows for.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "engine/aligned_vector.hpp"
#include "engine/threads.hpp"

namespace restitution::engine {

inline constexpr std::size_t mode_block = 256;
// Passes over at least this many blocks (12288 modes) run their blocks on OpenMP threads. Below,
// the fork costs more than a second core gives (the crossover is measured in docs/performance.md).
inline constexpr std::size_t parallel_blocks = 48;

template <class Real>
struct ModeArrays {            // constants of the internal modes j >= 2 (index 0 is mode 2)
  aligned_vector<Real> omega;  // omega_j
  // h_j / omega_j, h_j = g_j / sqrt(m_1). Every pass forms h_j as h_omega_j omega_j (one array,
  // 8 bytes a mode, less to stream and to fault in; within 1.5 ulp of g_j / sqrt(m_1), and the
  // same h_j in the impulse and in the sums, so the mapping stays consistent).
  aligned_vector<Real> h_omega;
  Real omega_max = 0;

  std::size_t size() const noexcept { return omega.size(); }
};

template <class Real>
struct Amplitudes {  // C_j = re + i im, internal modes, at the current reference time
  aligned_vector<Real> re, im;
};

template <class Real>
struct Phases {  // cos, sin of omega_j tau at one tau, from mode_sums_accurate
  aligned_vector<Real> cos, sin;
  Real tau = 0;
};

// Pairwise sum of per-block partial results, in a fixed order: the first half's sum plus the
// second half's, recursively, left in parts[0] (in place: returning each half's array by value
// would copy it at every level).
template <class T>
void pairwise_sum_in_place(T* parts, std::size_t count) {
  if (count <= 1) return;
  const std::size_t half = count / 2;
  pairwise_sum_in_place(parts, half);
  pairwise_sum_in_place(parts + half, count - half);
  for (std::size_t k = 0; k < parts[0].size(); ++k) parts[0][k] += parts[half][k];
}
template <class T>
T pairwise_sum(T* parts, std::size_t count) {  // (overwrites the parts)
  if (count == 0) return T{};
  pairwise_sum_in_place(parts, count);
  return parts[0];
}

// The arrays of modes [first, first + count) of a spectrum (omega_j, g_j), for particle 1 of mass
// first_mass. omega_max is the whole spectrum's highest frequency: a bound for any subset.
template <class Real>
ModeArrays<Real> mode_arrays(const std::vector<double>& omega, const std::vector<double>& g,
                             std::size_t first, std::size_t count, double first_mass) {
  ModeArrays<Real> m;
  const Real root_m1 = std::sqrt(static_cast<Real>(first_mass));
  m.omega.resize(count);
  m.h_omega.resize(count);
  for (std::size_t j = 0; j < count; ++j) {
    const Real w = static_cast<Real>(omega[first + j]);
    m.omega[j] = w;
    m.h_omega[j] = static_cast<Real>(g[first + j]) / root_m1 / w;
  }
  m.omega_max = count > 0 ? static_cast<Real>(omega.back()) : Real(0);
  return m;
}

inline std::size_t mode_blocks(std::size_t begin, std::size_t end) {
  return (end - begin + mode_block - 1) / mode_block;
}

// The sum over the blocks of [begin, end) of body(first, last) -> std::array, in a fixed order.
template <class Part, class Body>
Part block_sum(std::size_t begin, std::size_t end, const Body& body) {
  const std::size_t blocks = mode_blocks(begin, end);
  // Reused across passes (no allocation per pass); bound by reference here, because inside the
  // parallel region the name would denote each worker thread's own, empty buffer.
  thread_local std::vector<Part> buffer;
  std::vector<Part>& parts = buffer;
  parts.resize(blocks);
  Part* const slot = parts.data();
  const auto run = [&, slot](std::size_t b) {
    const std::size_t first = begin + b * mode_block;
    slot[b] = body(first, std::min(end, first + mode_block));
  };
  // Dynamic chunks: a thread that loses its core for a while delays its own block, not a share
  // fixed in advance. Each block writes its own slot, summed below in a fixed order.
  const int threads = blocks >= parallel_blocks ? loop_threads() : 1;
  if (threads > 1) {  // (an OpenMP `if` clause would still cost a fork per pass)
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (std::size_t b = 0; b < blocks; ++b) run(b);
  } else {
    for (std::size_t b = 0; b < blocks; ++b) run(b);
  }
  return pairwise_sum(parts.data(), parts.size());
}

}  // namespace restitution::engine

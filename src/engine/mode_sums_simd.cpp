// The double-precision fast pass and kick of mode_sums.hpp, instantiated here with vector sin/cos.
//
// glibc's libmvec provides SIMD sin/cos (<= 4 ulp). Declaring them `omp declare simd` lets gcc
// call the vector versions from the `omp simd` loops of mode_sums.hpp without -ffast-math (which
// would also relax the rest of the arithmetic). This file is compiled with -fno-builtin-sin/cos
// (so gcc does not fuse them into scalar sincos calls) and, by default, -march=native. Within a
// block the lanes accumulate in an order fixed at compile time and blocks combine pairwise, so a
// given binary gives bit-identical sums on every run. The accurate pass is not instantiated here.
#include <cmath>

extern "C" {
#pragma omp declare simd notinbranch
double sin(double) noexcept;
#pragma omp declare simd notinbranch
double cos(double) noexcept;
}

#include "engine/fast_pass.hpp"
#include "engine/mode_sums.hpp"

namespace restitution::engine {

bool anchor_phases_double_double() noexcept {
#if defined(__FMA__)
  return true;
#else
  return false;
#endif
}

template ModeSums<double> jet_sums<false, double>(const ModeArrays<double>&,
                                                  const Amplitudes<double>&, double,
                                                  Phases<double>*, std::size_t, std::size_t);
template KickSums<double> rotate_and_kick<double>(const ModeArrays<double>&, Amplitudes<double>&,
                                                  const Phases<double>&, double, double,
                                                  std::size_t, std::size_t);
template void anchor_pass<double>(const ModeArrays<double>&, Anchor<double>&, double, std::size_t,
                                  std::size_t);
template KickModel<double> kick_and_model<double>(const ModeArrays<double>&, Amplitudes<double>&,
                                                  const Anchor<double>&, double, double,
                                                  std::size_t, std::size_t, bool, bool);
template std::array<double, model_order - 3> model_0_sums<double>(const ModeArrays<double>&,
                                                                  const Amplitudes<double>&,
                                                                  std::size_t, std::size_t);

}  // namespace restitution::engine

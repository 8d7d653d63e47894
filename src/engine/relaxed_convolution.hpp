#pragma once
// The far field of the convolution engine: an online ("relaxed") causal convolution
//
//   F_m = sum_{k < K} a_k b_{m-k},   b_d for d >= 1 (the kernel),
//
// for two kernels at once (channels c = 0, 1: the engine's G and G'), which share the inputs'
// transforms,
// whose inputs a_k arrive one at a time (push) and whose outputs are wanted a short way ahead
// of the inputs: F_m is complete (holds every pushed a_k) for K <= m < K + lookahead.
//
// Lags are cut into a direct part [1, D_0), added at each push (O(D_0) per input), and segments
// s = 0, 1, ...: lags [D_s, D_s + B_s) with B_s = B_0 2^s and D_s = B_s + lookahead. When the
// input block [K - B_s, K) completes, its product with segment s (one FFT pair of size 2 B_s,
// FFTW) is added to F over m >= K - B_s + D_s = K + lookahead: never an output already in use
// (Gardner's partitioned convolution, JAES 1995, with doubling blocks). Per input the work is
// O(log^2 K); memory O(K). The order of every sum is fixed by K alone, so F is the same in
// every run (no threads inside).
#include <complex>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "engine/fft.hpp"

namespace restitution::engine {

class RelaxedConvolution {
 public:
  static constexpr int channels = 2;
  // Fills out0[i] = b_{first + i} and out1[i] = b'_{first + i}, first >= 0, the two kernels;
  // asked for growing ranges (each lag once).
  using KernelSource =
      std::function<void(std::size_t first, std::span<double> out0, std::span<double> out1)>;
  RelaxedConvolution(std::size_t lookahead, std::size_t base_block, KernelSource source);
  ~RelaxedConvolution();

  void push(double a);  // a_K, K = pushed()
  std::size_t pushed() const noexcept { return a_.size(); }
  std::size_t lookahead() const noexcept { return lookahead_; }
  // F_m of channel c for pushed() <= m < pushed() + lookahead() (std::logic_error elsewhere).
  double output(int c, std::size_t m) const;
  // b_d of channel c for 0 <= d (the kernel samples computed so far are extended as needed).
  double kernel(int c, std::size_t d);
  const std::vector<double>& inputs() const noexcept { return a_; }

  // The state for a checkpoint: inputs and outputs; kernel and spectra are recomputed.
  const std::vector<double>& raw_outputs(int c) const noexcept { return f_[c]; }
  void restore(std::vector<double> inputs, std::vector<double> outputs0,
               std::vector<double> outputs1);

 private:
  struct Segment {
    std::size_t block, first_lag;
    std::unique_ptr<Fft> forward, inverse;
    FftwBuffer<std::complex<double>> spectrum[channels];  // of b over [first_lag, + block)
  };
  std::size_t lookahead_, base_, direct_;
  KernelSource source_;
  std::vector<double> a_, f_[channels], b_[channels];
  std::vector<std::unique_ptr<Segment>> segments_;
  FftwBuffer<double> real_work_;
  FftwBuffer<std::complex<double>> complex_work_, product_;
  std::size_t work_size_ = 0;

  void ensure_kernel(std::size_t lags);  // b_ holds b_0 .. b_{lags-1}
  void ensure_outputs(std::size_t size);
  Segment& segment(std::size_t s);
  void apply_block(std::size_t s);
};

}  // namespace restitution::engine

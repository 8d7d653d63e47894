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
// O(log^2 K). The order of every sum is fixed by K alone, so F is the same in every run (no
// threads inside).
//
// Memory, O(K) with small constants (at K = 2^27 cells, a 10^8-particle chain, ~10 GB): the
// inputs; the outputs only from the current cell on (ChunkedSeries, the past freed); the kernel
// as real samples, b over [D_s, D_s + B_s) per segment, transformed at each use for all but the
// small segments (a kernel spectrum is twice its samples, and the FFTs are a few per cent of the
// engine's time); and the work space of one in-place transform pair, of at most 2^24 points (a
// longer segment is applied in parts, Limits). The kernel samples at lags below `near_lags` are
// held once, for the direct part and the caller's short sums.
#include <complex>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "engine/chunked_series.hpp"
#include "engine/fft.hpp"

namespace restitution::engine {

// Segments up to spectrum_blocks keep their kernel's spectrum (all of them together a few MB);
// larger ones keep the samples and transform them at each use. No transform is longer than
// 2 max_block: a segment of B > max_block lags is applied as (B / max_block)^2 products,
// summed in the frequency domain per output offset. (A transform of 2^28 points costs ~3.5
// GB in FFTW's plans and as much in work space; those of 2^24, ~0.9 GB together, for
// (B / max_block)^2 products at the few applications of the largest segments.)
struct RelaxedLimits {
  std::size_t spectrum_blocks = std::size_t{1} << 15;
  std::size_t max_block = std::size_t{1} << 23;
};

class RelaxedConvolution {
 public:
  static constexpr int channels = 2;
  // Fills out0[i] = b_{first + i} and out1[i] = b'_{first + i}, first >= 0, the two kernels;
  // called for fixed ranges: [0, near_lags), then each segment's lags.
  using KernelSource =
      std::function<void(std::size_t first, std::span<double> out0, std::span<double> out1)>;
  using Limits = RelaxedLimits;
  RelaxedConvolution(std::size_t lookahead, std::size_t base_block, KernelSource source,
                     std::size_t near_lags = 4096, Limits limits = {});
  ~RelaxedConvolution();

  void push(double a);  // a_K, K = pushed()
  std::size_t pushed() const noexcept { return inputs_.end(); }
  std::size_t lookahead() const noexcept { return lookahead_; }
  // F_m of channel c for pushed() <= m < pushed() + lookahead() (std::logic_error elsewhere).
  double output(int c, std::size_t m) const;
  // b_d of channel c for d < near_lags().
  double kernel(int c, std::size_t d) const;
  std::size_t near_lags() const noexcept { return near_[0].size(); }
  const ChunkedSeries& inputs() const noexcept { return inputs_; }
  // The outputs held from pushed() on (F_m, m >= pushed(), with every pushed input's share):
  // with the inputs, the state of a checkpoint (kernel and segments are recomputed).
  const ChunkedSeries& outputs(int c) const noexcept { return f_[c]; }
  void restore(std::span<const double> inputs, std::span<const double> outputs0,
               std::span<const double> outputs1);
  // Frees everything but the inputs (after the last push; output() is then unavailable).
  void release_work();

 private:
  struct Segment {
    std::size_t block, first_lag;
    std::unique_ptr<Fft> forward, inverse;                // in place, size 2 B (B <= max_block)
    FftwBuffer<std::complex<double>> spectrum[channels];  // small segments: b's, scaled
    std::vector<double> samples[channels];                // the others: b over [first_lag, + B)
  };
  std::size_t lookahead_, base_, direct_;
  Limits limits_;
  KernelSource source_;
  std::vector<double> near_[channels];
  ChunkedSeries inputs_, f_[channels];
  std::vector<std::unique_ptr<Segment>> segments_;
  FftwBuffer<double> input_work_, kernel_work_;  // 2 B + 2 doubles each
  std::size_t work_size_ = 0;
  bool released_ = false;  // release_work() was called

  // Segments longer than max_block: shared plans and work space.
  std::unique_ptr<Fft> part_forward_, part_inverse_;
  FftwBuffer<double> part_input_, part_kernel_;
  FftwBuffer<std::complex<double>> part_sum_[channels];

  Segment& segment(std::size_t s);
  void apply_block(std::size_t s);
  void apply_in_parts(Segment& seg);
  // to[0, count) = inputs [first, first + count), to[count, padded) = 0.
  void load_inputs(std::size_t first, std::size_t count, double* to, std::size_t padded) const;
  // Outputs [first, first + count) of channel c += from[0, count).
  void add_outputs(int c, std::size_t first, std::size_t count, const double* from);
};

}  // namespace restitution::engine

#include "engine/relaxed_convolution.hpp"

#include <algorithm>
#include <stdexcept>

namespace restitution::engine {

RelaxedConvolution::RelaxedConvolution(std::size_t lookahead, std::size_t base_block,
                                       KernelSource source, std::size_t near_lags, Limits limits)
    : lookahead_(lookahead),
      base_(base_block),
      direct_(base_block + lookahead),
      limits_(limits),
      source_(std::move(source)) {
  const auto power_of_two = [](std::size_t x) { return x >= 2 && (x & (x - 1)) == 0; };
  if (lookahead == 0 || !power_of_two(base_block))
    throw std::invalid_argument("RelaxedConvolution: base block must be a power of two >= 2");
  if (!power_of_two(limits.max_block) || limits.max_block < base_block)
    throw std::invalid_argument("RelaxedConvolution: max_block must be a power of two >= base");
  if (near_lags < direct_) throw std::invalid_argument("RelaxedConvolution: near_lags too short");
  for (auto& b : near_) b.resize(near_lags);
  source_(0, near_[0], near_[1]);
  for (auto& f : f_) f.extend(direct_ + lookahead_);
}

RelaxedConvolution::~RelaxedConvolution() = default;

double RelaxedConvolution::kernel(int c, std::size_t d) const {
  if (d >= near_[c].size()) throw std::logic_error("RelaxedConvolution: kernel beyond near lags");
  return near_[c][d];
}

RelaxedConvolution::Segment& RelaxedConvolution::segment(std::size_t s) {
  while (segments_.size() <= s) {
    const std::size_t index = segments_.size();
    auto seg = std::make_unique<Segment>();
    seg->block = base_ << index;
    seg->first_lag = seg->block + lookahead_;
    const std::size_t B = seg->block, size = 2 * B;
    if (B <= limits_.max_block) {
      seg->forward = std::make_unique<Fft>(Fft::Kind::real_to_complex, size, true);
      seg->inverse = std::make_unique<Fft>(Fft::Kind::complex_to_real, size, true);
    }
    for (auto& b : seg->samples) b.resize(B);
    if (seg->first_lag + B <= near_lags()) {
      for (int c = 0; c < channels; ++c)
        std::copy_n(near_[c].data() + seg->first_lag, B, seg->samples[c].data());
    } else {
      source_(seg->first_lag, seg->samples[0], seg->samples[1]);
    }
    if (B <= limits_.spectrum_blocks) {
      // The inverse transform is unnormalised: fold 1 / size into the kernel's spectrum once.
      const double scale = 1.0 / static_cast<double>(size);
      for (int c = 0; c < channels; ++c) {
        FftwBuffer<double> padded = fftw_doubles(size + 2);
        std::copy_n(seg->samples[c].data(), B, padded.get());
        auto* spectrum = reinterpret_cast<std::complex<double>*>(padded.get());
        seg->forward->forward_real(padded.get(), spectrum);
        seg->spectrum[c] = fftw_complexes(B + 1);
        for (std::size_t i = 0; i <= B; ++i) seg->spectrum[c][i] = spectrum[i] * scale;
        std::vector<double>().swap(seg->samples[c]);
      }
    }
    segments_.push_back(std::move(seg));
  }
  return *segments_[s];
}

void RelaxedConvolution::load_inputs(std::size_t first, std::size_t count, double* to,
                                     std::size_t padded) const {
  inputs_.for_pieces(first, count, [&](std::span<const double> piece, std::size_t at) {
    std::copy(piece.begin(), piece.end(), to + at);
  });
  std::fill(to + count, to + padded, 0.0);
}

void RelaxedConvolution::add_outputs(int c, std::size_t first, std::size_t count,
                                     const double* from) {
  f_[c].extend(first + count);
  f_[c].for_pieces(first, count, [&](std::span<double> piece, std::size_t at) {
    for (std::size_t i = 0; i < piece.size(); ++i) piece[i] += from[at + i];
  });
}

void RelaxedConvolution::apply_block(std::size_t s) {
  Segment& seg = segment(s);
  if (seg.block > limits_.max_block) {
    apply_in_parts(seg);
    return;
  }
  const std::size_t B = seg.block, size = 2 * B, K = pushed();
  if (work_size_ < size) {
    // Free the old work space before taking the new (at 2^28 points each pair is 4 GB).
    input_work_.reset();
    kernel_work_.reset();
    input_work_ = fftw_doubles(size + 2);
    kernel_work_ = fftw_doubles(size + 2);
    work_size_ = size;
  }
  double* r = input_work_.get();
  load_inputs(K - B, B, r, size + 2);
  auto* x = reinterpret_cast<std::complex<double>*>(r);
  seg.forward->forward_real(r, x);
  const std::size_t first = K - B + seg.first_lag;
  const double scale = 1.0 / static_cast<double>(size);
  for (int c = 0; c < channels; ++c) {
    double* q = kernel_work_.get();
    auto* p = reinterpret_cast<std::complex<double>*>(q);
    if (seg.spectrum[c]) {
      for (std::size_t i = 0; i <= B; ++i) p[i] = x[i] * seg.spectrum[c][i];
    } else {
      std::copy_n(seg.samples[c].data(), B, q);
      std::fill(q + B, q + size + 2, 0.0);
      seg.forward->forward_real(q, p);
      for (std::size_t i = 0; i <= B; ++i) p[i] = x[i] * (p[i] * scale);
    }
    seg.inverse->backward_real(p, q);
    // q[i] = sum over the block's k and the segment's d with (k - (K - B)) + (d - D_s) = i.
    add_outputs(c, first, size - 1, q);
  }
}

void RelaxedConvolution::apply_in_parts(Segment& seg) {
  // x_i = the block's inputs [K - B + i M, + M), k_j = the segment's lags [D + j M, + M): the
  // product's part at offset s M is sum_{i + j = s} x_i * k_j, one inverse transform per s and
  // channel. Parts are recomputed rather than kept (keeping them is the memory this saves).
  const std::size_t M = limits_.max_block, size = 2 * M, P = seg.block / M, K = pushed();
  if (!part_forward_) {
    part_forward_ = std::make_unique<Fft>(Fft::Kind::real_to_complex, size, true);
    part_inverse_ = std::make_unique<Fft>(Fft::Kind::complex_to_real, size, true);
    part_input_ = fftw_doubles(size + 2);
    part_kernel_ = fftw_doubles(size + 2);
    for (auto& a : part_sum_) a = fftw_complexes(M + 1);
  }
  const double scale = 1.0 / static_cast<double>(size);
  double* r = part_input_.get();
  double* q = part_kernel_.get();
  auto* x = reinterpret_cast<std::complex<double>*>(r);
  auto* p = reinterpret_cast<std::complex<double>*>(q);
  for (std::size_t part = 0; part + 1 < 2 * P; ++part) {
    for (auto& a : part_sum_) std::fill(a.get(), a.get() + M + 1, std::complex<double>{});
    for (std::size_t i = part < P ? 0 : part - P + 1; i <= std::min(part, P - 1); ++i) {
      const std::size_t j = part - i;
      load_inputs(K - seg.block + i * M, M, r, size + 2);
      part_forward_->forward_real(r, x);
      for (int c = 0; c < channels; ++c) {
        std::copy_n(seg.samples[c].data() + j * M, M, q);
        std::fill(q + M, q + size + 2, 0.0);
        part_forward_->forward_real(q, p);
        std::complex<double>* acc = part_sum_[c].get();
        for (std::size_t f = 0; f <= M; ++f) acc[f] += x[f] * p[f];
      }
    }
    const std::size_t first = K - seg.block + seg.first_lag + part * M;
    for (int c = 0; c < channels; ++c) {
      std::complex<double>* acc = part_sum_[c].get();
      for (std::size_t f = 0; f <= M; ++f) p[f] = acc[f] * scale;
      part_inverse_->backward_real(p, q);
      add_outputs(c, first, size - 1, q);
    }
  }
}

void RelaxedConvolution::push(double a) {
  const std::size_t k = pushed();
  inputs_.push_back(a);
  for (int c = 0; c < channels; ++c) {
    f_[c].extend(k + direct_ + lookahead_ + 1);
    const double* b = near_[c].data();
    f_[c].for_pieces(k + 1, direct_ - 1, [&](std::span<double> piece, std::size_t at) {
      for (std::size_t i = 0; i < piece.size(); ++i) piece[i] += a * b[1 + at + i];
    });
  }
  const std::size_t K = k + 1;
  for (std::size_t s = 0; (base_ << s) <= K; ++s) {
    if (K % (base_ << s) != 0) break;  // blocks of 2B complete only where those of B do
    apply_block(s);
  }
  for (auto& f : f_) f.drop_before(K);
}

double RelaxedConvolution::output(int c, std::size_t m) const {
  const std::size_t K = pushed();
  if (released_ || m < K || m >= K + lookahead_)
    throw std::logic_error("RelaxedConvolution: output outside the complete window");
  return m < f_[c].end() ? f_[c][m] : 0.0;
}

void RelaxedConvolution::restore(std::span<const double> inputs, std::span<const double> outputs0,
                                 std::span<const double> outputs1) {
  inputs_ = ChunkedSeries();
  for (const double a : inputs) inputs_.push_back(a);
  const std::size_t K = pushed();
  const std::span<const double> outputs[channels] = {outputs0, outputs1};
  for (int c = 0; c < channels; ++c) {
    f_[c] = ChunkedSeries();
    f_[c].extend(std::max(K + outputs[c].size(), K + direct_ + lookahead_ + 1));
    f_[c].drop_before(K);
    for (std::size_t i = 0; i < outputs[c].size(); ++i) f_[c][K + i] = outputs[c][i];
  }
  // The segments that blocks so far used, rebuilt as they were.
  for (std::size_t s = 0; (base_ << s) <= K; ++s) segment(s);
}

void RelaxedConvolution::release_work() {
  segments_.clear();
  for (auto& f : f_) f = ChunkedSeries();
  input_work_.reset();
  kernel_work_.reset();
  part_forward_.reset();
  part_inverse_.reset();
  part_input_.reset();
  part_kernel_.reset();
  for (auto& a : part_sum_) a.reset();
  work_size_ = 0;
  released_ = true;
}

}  // namespace restitution::engine

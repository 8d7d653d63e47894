#include "engine/relaxed_convolution.hpp"

#include <algorithm>
#include <stdexcept>

namespace restitution::engine {

RelaxedConvolution::RelaxedConvolution(std::size_t lookahead, std::size_t base_block,
                                       KernelSource source)
    : lookahead_(lookahead),
      base_(base_block),
      direct_(base_block + lookahead),
      source_(std::move(source)) {
  if (lookahead == 0 || base_block < 2 || (base_block & (base_block - 1)) != 0)
    throw std::invalid_argument("RelaxedConvolution: base block must be a power of two >= 2");
  ensure_kernel(direct_);
  ensure_outputs(direct_ + lookahead_);
}

RelaxedConvolution::~RelaxedConvolution() = default;

void RelaxedConvolution::ensure_kernel(std::size_t lags) {
  // In batches [0, 4096), [4096, 8192), [8192, 16384), ...: each lag computed once, in few large
  // batches whose bounds do not depend on the order of the requests (a resumed run recomputes
  // the very same samples).
  while (b_[0].size() < lags) {
    const std::size_t first = b_[0].size();
    const std::size_t target = first == 0 ? std::size_t{4096} : 2 * first;
    for (auto& b : b_) b.resize(target);
    source_(first, std::span<double>(b_[0].data() + first, target - first),
            std::span<double>(b_[1].data() + first, target - first));
  }
}

double RelaxedConvolution::kernel(int c, std::size_t d) {
  ensure_kernel(d + 1);
  return b_[c][d];
}

void RelaxedConvolution::ensure_outputs(std::size_t size) {
  for (auto& f : f_) {
    if (size <= f.size()) continue;
    if (size > f.capacity()) f.reserve(std::max(size, 2 * f.capacity()));
    f.resize(size, 0.0);
  }
}

RelaxedConvolution::Segment& RelaxedConvolution::segment(std::size_t s) {
  while (segments_.size() <= s) {
    const std::size_t index = segments_.size();
    auto seg = std::make_unique<Segment>();
    seg->block = base_ << index;
    seg->first_lag = seg->block + lookahead_;
    const std::size_t size = 2 * seg->block;
    seg->forward = std::make_unique<Fft>(Fft::Kind::real_to_complex, size);
    seg->inverse = std::make_unique<Fft>(Fft::Kind::complex_to_real, size);
    ensure_kernel(seg->first_lag + seg->block);
    FftwBuffer<double> padded = fftw_doubles(size);
    for (int c = 0; c < channels; ++c) {
      std::copy_n(b_[c].data() + seg->first_lag, seg->block, padded.get());
      std::fill(padded.get() + seg->block, padded.get() + size, 0.0);
      seg->spectrum[c] = fftw_complexes(seg->block + 1);
      seg->forward->forward_real(padded.get(), seg->spectrum[c].get());
      // The inverse transform is unnormalised: fold 1 / size into the kernel's spectrum once.
      const double scale = 1.0 / static_cast<double>(size);
      for (std::size_t i = 0; i <= seg->block; ++i) seg->spectrum[c][i] *= scale;
    }
    segments_.push_back(std::move(seg));
  }
  return *segments_[s];
}

void RelaxedConvolution::apply_block(std::size_t s) {
  Segment& seg = segment(s);
  const std::size_t B = seg.block, size = 2 * B, K = a_.size();
  if (work_size_ < size) {
    real_work_ = fftw_doubles(size);
    complex_work_ = fftw_complexes(size / 2 + 1);
    product_ = fftw_complexes(size / 2 + 1);
    work_size_ = size;
  }
  double* r = real_work_.get();
  std::copy_n(a_.data() + (K - B), B, r);
  std::fill(r + B, r + size, 0.0);
  std::complex<double>* x = complex_work_.get();
  seg.forward->forward_real(r, x);
  const std::size_t first = K - B + seg.first_lag;
  ensure_outputs(first + size - 1);
  for (int c = 0; c < channels; ++c) {
    std::complex<double>* p = product_.get();
    for (std::size_t i = 0; i <= B; ++i) p[i] = x[i] * seg.spectrum[c][i];
    seg.inverse->backward_real(p, r);
    // r[i] = sum over the block's k and the segment's d with (k - (K - B)) + (d - D_s) = i.
    double* f = f_[c].data() + first;
    for (std::size_t i = 0; i + 1 < size; ++i) f[i] += r[i];
  }
}

void RelaxedConvolution::push(double a) {
  const std::size_t k = a_.size();
  a_.push_back(a);
  ensure_outputs(k + direct_ + lookahead_ + 1);
  for (int c = 0; c < channels; ++c) {
    double* f = f_[c].data() + k;
    const double* b = b_[c].data();
    for (std::size_t d = 1; d < direct_; ++d) f[d] += a * b[d];
  }
  const std::size_t K = k + 1;
  for (std::size_t s = 0; (base_ << s) <= K; ++s) {
    if (K % (base_ << s) != 0) break;  // blocks of 2B complete only where those of B do
    apply_block(s);
  }
}

double RelaxedConvolution::output(int c, std::size_t m) const {
  const std::size_t K = a_.size();
  if (m < K || m >= K + lookahead_)
    throw std::logic_error("RelaxedConvolution: output outside the complete window");
  return m < f_[c].size() ? f_[c][m] : 0.0;
}

void RelaxedConvolution::restore(std::vector<double> inputs, std::vector<double> outputs0,
                                 std::vector<double> outputs1) {
  a_ = std::move(inputs);
  f_[0] = std::move(outputs0);
  f_[1] = std::move(outputs1);
  ensure_outputs(a_.size() + direct_ + lookahead_ + 1);
  // The segments that blocks so far used, and the kernel, rebuilt as they were.
  for (std::size_t s = 0; (base_ << s) <= a_.size(); ++s) segment(s);
}

}  // namespace restitution::engine

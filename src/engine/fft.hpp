#pragma once
// FFTW (libfftw3) behind a small interface: plans made under one lock (FFTW's planner is not
// thread-safe, and sweeps run engines on several threads at once), FFTW_ESTIMATE only, so that
// a transform is the same sequence of operations in every run and results are bit-reproducible.
#include <complex>
#include <cstddef>
#include <memory>

namespace restitution::engine {

// Storage FFTW aligns (fftw_malloc), freed with fftw_free.
struct FftwFree {
  void operator()(void* p) const noexcept;
};
template <class T>
using FftwBuffer = std::unique_ptr<T[], FftwFree>;
FftwBuffer<double> fftw_doubles(std::size_t count);                  // zeroed
FftwBuffer<std::complex<double>> fftw_complexes(std::size_t count);  // zeroed

// The smallest size >= n whose factors are 2, 3, 5 and 7 (FFTW's fast sizes).
std::size_t fast_fft_size(std::size_t n);

// A planned transform of fixed size on caller buffers from fftw_doubles/fftw_complexes (FFTW's
// new-array execute functions need the planned alignment). Real transforms are out of place, or
// in place (in_place: one buffer of 2 (size/2 + 1) doubles, called with in == out), which halves
// the work space of the largest transforms.
class Fft {
 public:
  enum class Kind { complex_backward, real_to_complex, complex_to_real };
  Fft(Kind kind, std::size_t size, bool in_place = false);
  ~Fft();
  Fft(const Fft&) = delete;
  Fft& operator=(const Fft&) = delete;
  std::size_t size() const noexcept { return size_; }
  // complex_backward, in place: data[k] <- sum_l data[l] e^{+2 pi i l k / size}.
  void backward(std::complex<double>* data) const;
  // real_to_complex: out[k] = sum_l in[l] e^{-2 pi i l k / size}, k = 0..size/2 (size even).
  void forward_real(double* in, std::complex<double>* out) const;
  // complex_to_real: out[l] = sum_k in[k] e^{+2 pi i l k / size} over the Hermitian whole
  // (unnormalised; destroys in).
  void backward_real(std::complex<double>* in, double* out) const;

 private:
  Kind kind_;
  std::size_t size_;
  void* plan_ = nullptr;
};

}  // namespace restitution::engine

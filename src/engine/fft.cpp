#include "engine/fft.hpp"

#include <fftw3.h>

#include <cstring>
#include <mutex>
#include <new>
#include <stdexcept>

namespace restitution::engine {
namespace {

std::mutex& planner_lock() {
  static std::mutex lock;
  return lock;
}

void* untouched(std::size_t bytes) {
  void* p = fftw_malloc(bytes == 0 ? 1 : bytes);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void* allocate(std::size_t bytes) {
  void* p = untouched(bytes);
  std::memset(p, 0, bytes);
  return p;
}

}  // namespace

void FftwFree::operator()(void* p) const noexcept {
  fftw_free(p);
}

FftwBuffer<double> fftw_doubles(std::size_t count) {
  return FftwBuffer<double>(static_cast<double*>(allocate(count * sizeof(double))));
}

FftwBuffer<std::complex<double>> fftw_complexes(std::size_t count) {
  return FftwBuffer<std::complex<double>>(
      static_cast<std::complex<double>*>(allocate(count * sizeof(std::complex<double>))));
}

std::size_t fast_fft_size(std::size_t n) {
  for (std::size_t m = std::max<std::size_t>(n, 1);; ++m) {
    std::size_t r = m;
    for (const std::size_t f : {2u, 3u, 5u, 7u}) {
      while (r % f == 0) r /= f;
    }
    if (r == 1) return m;
  }
}

Fft::Fft(Kind kind, std::size_t size, bool in_place) : kind_(kind), size_(size) {
  if (size == 0 || (kind != Kind::complex_backward && size % 2 != 0))
    throw std::invalid_argument("Fft size");
  const int n = static_cast<int>(size);
  if (static_cast<std::size_t>(n) != size) throw std::invalid_argument("Fft size above 2^31");
  // Planning needs buffers of the right alignment; FFTW_ESTIMATE does not touch them, so they
  // stay unwritten (pages never touched cost no memory: a plan of 2^28 points costs none).
  const std::size_t complexes = kind == Kind::complex_backward ? size : size / 2 + 1;
  const bool real_buffer = kind != Kind::complex_backward && !in_place;
  const std::unique_ptr<void, FftwFree> c(untouched(complexes * sizeof(fftw_complex)));
  const std::unique_ptr<void, FftwFree> r(untouched(real_buffer ? size * sizeof(double) : 1));
  auto* cc = static_cast<fftw_complex*>(c.get());
  double* rr = in_place ? reinterpret_cast<double*>(cc) : static_cast<double*>(r.get());
  std::lock_guard guard(planner_lock());
  switch (kind) {
    case Kind::complex_backward:
      plan_ = fftw_plan_dft_1d(n, cc, cc, FFTW_BACKWARD, FFTW_ESTIMATE);
      break;
    case Kind::real_to_complex:
      plan_ = fftw_plan_dft_r2c_1d(n, rr, cc, FFTW_ESTIMATE);
      break;
    case Kind::complex_to_real:
      plan_ = fftw_plan_dft_c2r_1d(n, cc, rr, FFTW_ESTIMATE);
      break;
  }
  if (plan_ == nullptr) throw std::runtime_error("FFTW could not plan a transform");
}

Fft::~Fft() {
  std::lock_guard guard(planner_lock());
  fftw_destroy_plan(static_cast<fftw_plan>(plan_));
}

void Fft::backward(std::complex<double>* data) const {
  fftw_execute_dft(static_cast<fftw_plan>(plan_), reinterpret_cast<fftw_complex*>(data),
                   reinterpret_cast<fftw_complex*>(data));
}

void Fft::forward_real(double* in, std::complex<double>* out) const {
  fftw_execute_dft_r2c(static_cast<fftw_plan>(plan_), in, reinterpret_cast<fftw_complex*>(out));
}

void Fft::backward_real(std::complex<double>* in, double* out) const {
  fftw_execute_dft_c2r(static_cast<fftw_plan>(plan_), reinterpret_cast<fftw_complex*>(in), out);
}

}  // namespace restitution::engine

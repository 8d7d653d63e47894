#include "engine/nufft.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "engine/bessel_series.hpp"
#include "engine/fft.hpp"

namespace restitution::engine {
namespace {

constexpr int half_width = 10;

// The kernel on |x| <= w: I0 by its power series in z = 1 - (x/w)^2 (all terms positive).
class Kernel {
 public:
  Kernel() {
    const double w = half_width;
    beta_ = std::numbers::pi * w * std::sqrt(2.25 - 0.8 / (w * w));
    series_ = bessel_i0_series(beta_);
  }
  // phi(x - l) for l = first .. first + 2w (the 2w + 1 points a spreading touches), vectorised.
  void spread_weights(double x, long long first, double* out) const noexcept {
    constexpr int count = 2 * half_width + 1;
    double z[count];
    for (int i = 0; i < count; ++i) {
      const double u = (x - static_cast<double>(first + i)) / half_width;
      z[i] = 1 - u * u;
      out[i] = 0;
    }
    for (std::size_t k = series_.size(); k-- > 0;) {
      const double c = series_[k];
#pragma omp simd
      for (int i = 0; i < count; ++i) out[i] = out[i] * z[i] + c;
    }
    for (int i = 0; i < count; ++i) {
      if (z[i] < 0) out[i] = 0;
    }
  }
  double operator()(double x) const noexcept {
    const double u = x / half_width, z = 1 - u * u;
    if (z <= 0) return z == 0 ? 1.0 : 0.0;
    double s = 0;
    for (std::size_t k = series_.size(); k-- > 0;) s = s * z + series_[k];
    return s;
  }
  // phi^(nu) = integral phi(x) e^{-2 pi i x nu} dx.
  double transform(double nu) const noexcept {
    const double w = half_width, k = 2 * std::numbers::pi * w * nu;
    const double d = beta_ * beta_ - k * k;
    if (d > 0) {
      const double r = std::sqrt(d);
      return 2 * w * std::sinh(r) / r;
    }
    if (d == 0) return 2 * w;
    const double r = std::sqrt(-d);
    return 2 * w * std::sin(r) / r;
  }

 private:
  double beta_ = 0;
  std::vector<double> series_;
};

const Kernel& kernel() {
  static const Kernel k;
  return k;
}

std::size_t wrap(long long l, std::size_t size) {
  const long long m = static_cast<long long>(size);
  long long r = l % m;
  return static_cast<std::size_t>(r < 0 ? r + m : r);
}

}  // namespace

std::complex<double> unit_phase(double xi, long long k) {
  // xi k = p + e exactly (fma), and only the fraction of a turn matters: the angle keeps the
  // precision of xi however large k is.
  const double kd = static_cast<double>(k);
  const double p = xi * kd, e = std::fma(xi, kd, -p);
  const double turns = (p - std::floor(p)) + e;
  return std::polar(1.0, 2 * std::numbers::pi * turns);
}

void nufft_type1(std::span<const double> xi, std::span<const std::complex<double>> c,
                 std::span<std::complex<double>> out) {
  const std::span<const std::complex<double>> cs[1] = {c};
  const std::span<std::complex<double>> outs[1] = {out};
  nufft_type1(xi, cs, outs);
}

void nufft_type1(std::span<const double> xi,
                 std::span<const std::span<const std::complex<double>>> c,
                 std::span<const std::span<std::complex<double>>> out) {
  const std::size_t sets = c.size();
  if (out.size() != sets || sets == 0) throw std::invalid_argument("nufft_type1: sets");
  Type1Sums sums(out[0].size(), sets);
  sums.spread(xi, c);
  sums.finish(out);
}

Type1Sums::Type1Sums(std::size_t outputs, std::size_t sets) : outputs_(outputs) {
  if (outputs % 2 != 0) throw std::invalid_argument("nufft_type1: odd output size");
  if (sets == 0) throw std::invalid_argument("nufft_type1: sets");
  size_ = fast_fft_size(std::max<std::size_t>(2 * outputs, 4 * half_width));
  for (std::size_t s = 0; s < sets; ++s) grids_.push_back(fftw_complexes(size_));
}

Type1Sums::~Type1Sums() = default;

void Type1Sums::spread(std::span<const double> xi,
                       std::span<const std::span<const std::complex<double>>> c) {
  const std::size_t sets = grids_.size();
  if (c.size() != sets) throw std::invalid_argument("nufft_type1: sets");
  for (std::size_t s = 0; s < sets; ++s) {
    if (c[s].size() != xi.size()) throw std::invalid_argument("nufft_type1: sizes");
  }
  if (outputs_ == 0) return;
  const Kernel& phi = kernel();
  const double Ld = static_cast<double>(size_);
  double weights[2 * half_width + 1];
  for (std::size_t j = 0; j < xi.size(); ++j) {
    const double x = xi[j] * Ld;
    const long long first = static_cast<long long>(std::ceil(x - half_width));
    phi.spread_weights(x, first, weights);
    for (int i = 0; i <= 2 * half_width; ++i) {
      const std::size_t at = wrap(first + i, size_);
      for (std::size_t s = 0; s < sets; ++s) grids_[s][at] += weights[i] * c[s][j];
    }
  }
}

void Type1Sums::finish(std::span<const std::span<std::complex<double>>> out) {
  const std::size_t sets = grids_.size();
  if (out.size() != sets) throw std::invalid_argument("nufft_type1: sets");
  for (std::size_t s = 0; s < sets; ++s) {
    if (out[s].size() != outputs_) throw std::invalid_argument("nufft_type1: sizes");
  }
  if (outputs_ == 0) return;
  const Kernel& phi = kernel();
  const double Ld = static_cast<double>(size_);
  const Fft fft(Fft::Kind::complex_backward, size_);
  const long long half = static_cast<long long>(outputs_ / 2);
  for (std::size_t s = 0; s < sets; ++s) {
    fft.backward(grids_[s].get());
    for (std::size_t d = 0; d < outputs_; ++d) {
      const long long dp = static_cast<long long>(d) - half;
      out[s][d] = grids_[s][wrap(dp, size_)] / phi.transform(static_cast<double>(dp) / Ld);
    }
    grids_[s].reset();
  }
}

void nufft_type2(std::span<const double> a, std::span<const double> xi,
                 std::span<std::complex<double>> out) {
  nufft_type2(
      a.size(), [&](std::size_t k) { return a[k]; }, xi, out);
}

void nufft_type2(std::size_t K, const std::function<double(std::size_t)>& a,
                 std::span<const double> xi, std::span<std::complex<double>> out) {
  if (xi.size() != out.size()) throw std::invalid_argument("nufft_type2: sizes");
  if (K == 0) {
    for (auto& o : out) o = 0;
    return;
  }
  // The deconvolved grid is real (so are the a_k): its transform is Hermitian, and one in-place
  // real transform of L points (8 L bytes) gives it all.
  const std::size_t L = 2 * fast_fft_size(std::max<std::size_t>(K + 1, 2 * half_width));
  const Kernel& phi = kernel();
  const double Ld = static_cast<double>(L);
  // k = k' + K/2 with k' in [-K/2, K/2): the factor exp(2 pi i xi K/2) comes out of the sum.
  const long long shift = static_cast<long long>(K / 2);
  FftwBuffer<double> grid = fftw_doubles(L + 2);
  for (std::size_t k = 0; k < K; ++k) {
    const long long kp = static_cast<long long>(k) - shift;
    grid[wrap(kp, L)] = a(k) / phi.transform(static_cast<double>(kp) / Ld);
  }
  auto* spectrum = reinterpret_cast<std::complex<double>*>(grid.get());
  Fft(Fft::Kind::real_to_complex, L, true).forward_real(grid.get(), spectrum);
  // sum_m g_m e^{+2 pi i m l / L} = conj(R_l) for l <= L/2, R_{L-l} above (R the forward one).
  const auto at = [&](std::size_t l) {
    return l <= L / 2 ? std::conj(spectrum[l]) : spectrum[L - l];
  };
  for (std::size_t j = 0; j < xi.size(); ++j) {
    const double x = xi[j] * Ld;
    const long long first = static_cast<long long>(std::ceil(x - half_width));
    std::complex<double> sum = 0;
    for (long long l = first; l <= first + 2 * half_width; ++l) {
      sum += phi(x - static_cast<double>(l)) * at(wrap(l, L));
    }
    out[j] = sum * unit_phase(xi[j], shift);
  }
}

}  // namespace restitution::engine

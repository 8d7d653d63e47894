#include "engine/response_samples.hpp"

#include <algorithm>
#include <complex>
#include <numbers>

#include "engine/nufft.hpp"

namespace restitution::engine {

ResponseModes::ResponseModes(const Chain& chain, const Spectrum& spectrum, double h)
    : spectrum_(&spectrum), m1_(chain.masses.front()) {
  xi.reserve(spectrum.size() - 1);
  for (std::size_t j = 1; j < spectrum.size(); ++j)
    xi.push_back(spectrum.omega[j] * h / (2 * std::numbers::pi));
}

namespace {

// sum_j weight_j e^{2 pi i xi_j d} for d = first .. first + size - 1, centred on the range's
// middle so that the transform's phases stay small: the centre's phase exactly (unit_phase).
using Weight = double (ResponseModes::*)(std::size_t) const noexcept;

void exponential_sums(const ResponseModes& modes, Weight weight, std::size_t first,
                      std::size_t size, std::vector<std::complex<double>>& out) {
  const std::vector<double>& xi = modes.xi;
  const std::size_t D = size + (size % 2);
  const long long centre = static_cast<long long>(first + D / 2);
  std::vector<std::complex<double>> c(xi.size());
  for (std::size_t j = 0; j < xi.size(); ++j) c[j] = (modes.*weight)(j)*unit_phase(xi[j], centre);
  out.resize(D);
  nufft_type1(xi, c, out);
}

bool direct_is_cheaper(std::size_t modes, std::size_t size) {
  return static_cast<double>(modes) * static_cast<double>(size) < 2e5;
}

}  // namespace

void response_samples_direct(const ResponseModes& modes, std::size_t first, std::span<double> out) {
  for (std::size_t i = 0; i < out.size(); ++i) {
    const long long d = static_cast<long long>(first + i);
    double s = 0;
    for (std::size_t j = 0; j < modes.xi.size(); ++j)
      s += modes.c(j) * unit_phase(modes.xi[j], d).imag();
    out[i] = s;
  }
}

void response_samples(const ResponseModes& modes, std::size_t first, std::span<double> out) {
  if (direct_is_cheaper(modes.xi.size(), out.size())) {
    response_samples_direct(modes, first, out);
    return;
  }
  std::vector<std::complex<double>> sums;
  exponential_sums(modes, &ResponseModes::c, first, out.size(), sums);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = sums[i].imag();
}

void response_pair_samples(const ResponseModes& modes, std::size_t first, std::span<double> value,
                           std::span<double> slope) {
  if (direct_is_cheaper(modes.xi.size(), value.size())) {
    response_samples_direct(modes, first, value);
    response_derivative_samples(modes, first, slope);
    return;
  }
  // Ranges in pieces of at most 2^23 lags, and strengths a block of modes at a time: the work
  // space stays ~0.6 GB whatever the range and n (each piece costs one spreading of the modes,
  // so pieces are as long as that allows). The pieces depend on (first, size) alone.
  constexpr std::size_t piece = std::size_t{1} << 23, modes_block = 4096;
  std::vector<std::complex<double>> c0(std::min(modes_block, modes.xi.size())), c1(c0.size());
  for (std::size_t done = 0; done < value.size(); done += piece) {
    const std::size_t size = std::min(piece, value.size() - done), D = size + (size % 2);
    const long long centre = static_cast<long long>(first + done + D / 2);
    Type1Sums sums(D, 2);
    for (std::size_t j0 = 0; j0 < modes.xi.size(); j0 += modes_block) {
      const std::size_t count = std::min(modes_block, modes.xi.size() - j0);
      for (std::size_t i = 0; i < count; ++i) {
        const std::complex<double> phase = unit_phase(modes.xi[j0 + i], centre);
        c0[i] = modes.c(j0 + i) * phase;
        c1[i] = modes.g2(j0 + i) * phase;
      }
      const std::span<const std::complex<double>> cs[2] = {
          std::span<const std::complex<double>>(c0.data(), count),
          std::span<const std::complex<double>>(c1.data(), count)};
      sums.spread(std::span<const double>(modes.xi.data() + j0, count), cs);
    }
    std::vector<std::complex<double>> s0(D), s1(D);
    const std::span<std::complex<double>> outs[2] = {s0, s1};
    sums.finish(outs);
    for (std::size_t i = 0; i < size; ++i) {
      value[done + i] = s0[i].imag();
      slope[done + i] = s1[i].real();
    }
  }
}

void response_derivative_samples(const ResponseModes& modes, std::size_t first,
                                 std::span<double> out) {
  if (direct_is_cheaper(modes.xi.size(), out.size())) {
    for (std::size_t i = 0; i < out.size(); ++i) {
      const long long d = static_cast<long long>(first + i);
      double s = 0;
      for (std::size_t j = 0; j < modes.xi.size(); ++j)
        s += modes.g2(j) * unit_phase(modes.xi[j], d).real();
      out[i] = s;
    }
    return;
  }
  std::vector<std::complex<double>> sums;
  exponential_sums(modes, &ResponseModes::g2, first, out.size(), sums);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = sums[i].real();
}

}  // namespace restitution::engine

#include "engine/response_samples.hpp"

#include <complex>
#include <numbers>

#include "engine/nufft.hpp"

namespace restitution::engine {

ResponseModes::ResponseModes(const Chain& chain, const Spectrum& spectrum, double h) {
  const double m1 = chain.masses.front();
  for (std::size_t j = 1; j < spectrum.size(); ++j) {
    const double w = spectrum.omega[j];
    xi.push_back(w * h / (2 * std::numbers::pi));
    c.push_back(spectrum.g[j] * spectrum.g[j] / (m1 * w));
    g2.push_back(spectrum.g[j] * spectrum.g[j] / m1);
  }
}

namespace {

// sum_j weight_j e^{2 pi i xi_j d} for d = first .. first + size - 1, centred on the range's
// middle so that the transform's phases stay small: the centre's phase exactly (unit_phase).
void exponential_sums(const std::vector<double>& xi, const std::vector<double>& weight,
                      std::size_t first, std::size_t size, std::vector<std::complex<double>>& out) {
  const std::size_t D = size + (size % 2);
  const long long centre = static_cast<long long>(first + D / 2);
  std::vector<std::complex<double>> c(xi.size());
  for (std::size_t j = 0; j < xi.size(); ++j) c[j] = weight[j] * unit_phase(xi[j], centre);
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
      s += modes.c[j] * unit_phase(modes.xi[j], d).imag();
    out[i] = s;
  }
}

void response_samples(const ResponseModes& modes, std::size_t first, std::span<double> out) {
  if (direct_is_cheaper(modes.xi.size(), out.size())) {
    response_samples_direct(modes, first, out);
    return;
  }
  std::vector<std::complex<double>> sums;
  exponential_sums(modes.xi, modes.c, first, out.size(), sums);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = sums[i].imag();
}

void response_pair_samples(const ResponseModes& modes, std::size_t first, std::span<double> value,
                           std::span<double> slope) {
  if (direct_is_cheaper(modes.xi.size(), value.size())) {
    response_samples_direct(modes, first, value);
    response_derivative_samples(modes, first, slope);
    return;
  }
  const std::size_t size = value.size(), D = size + (size % 2);
  const long long centre = static_cast<long long>(first + D / 2);
  std::vector<std::complex<double>> c0(modes.xi.size()), c1(modes.xi.size());
  for (std::size_t j = 0; j < modes.xi.size(); ++j) {
    const std::complex<double> phase = unit_phase(modes.xi[j], centre);
    c0[j] = modes.c[j] * phase;
    c1[j] = modes.g2[j] * phase;
  }
  std::vector<std::complex<double>> s0(D), s1(D);
  const std::span<const std::complex<double>> cs[2] = {c0, c1};
  const std::span<std::complex<double>> outs[2] = {s0, s1};
  nufft_type1(modes.xi, cs, outs);
  for (std::size_t i = 0; i < size; ++i) {
    value[i] = s0[i].imag();
    slope[i] = s1[i].real();
  }
}

void response_derivative_samples(const ResponseModes& modes, std::size_t first,
                                 std::span<double> out) {
  if (direct_is_cheaper(modes.xi.size(), out.size())) {
    for (std::size_t i = 0; i < out.size(); ++i) {
      const long long d = static_cast<long long>(first + i);
      double s = 0;
      for (std::size_t j = 0; j < modes.xi.size(); ++j)
        s += modes.g2[j] * unit_phase(modes.xi[j], d).real();
      out[i] = s;
    }
    return;
  }
  std::vector<std::complex<double>> sums;
  exponential_sums(modes.xi, modes.g2, first, out.size(), sums);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = sums[i].real();
}

}  // namespace restitution::engine

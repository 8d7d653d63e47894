// The convolution engine's memory at its peak, without the hours of dynamics before it: for a
// homogeneous chain of n particles, the chain, its spectrum, the kernel's modes and the far
// field (relaxed_convolution.hpp, with the engine's lookahead and base block and the real kernel
// samples) driven through `cells` cells, which reaches the moment of the largest segment's first
// use (K = 2^p). Prints the peak RSS and the time; `make bench-large` runs it at n = 10^8.
//   build/far_field_probe N CELLS
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "engine/convolution_engine.hpp"
#include "engine/relaxed_convolution.hpp"
#include "engine/response_samples.hpp"
#include "restitution/chain.hpp"
#include "restitution/spectrum.hpp"

namespace {

double peak_rss_gb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024 / 1e9;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace restitution;
  if (argc != 3) {
    std::fprintf(stderr, "usage: far_field_probe N CELLS\n");
    return 2;
  }
  const std::size_t n = std::strtoull(argv[1], nullptr, 10);
  const std::size_t cells = std::strtoull(argv[2], nullptr, 10);
  const auto start = std::chrono::steady_clock::now();
  const Chain chain = homogeneous(n);
  const Spectrum spectrum = closed_form_spectrum(chain);
  const engine::ConvolutionGrid grid = engine::convolution_grid(spectrum);
  const engine::ResponseModes modes(chain, spectrum, grid.h);
  std::printf("n = %zu: chain, spectrum, modes: peak %.2f GB\n", n, peak_rss_gb());
  // The engine's parameters (convolution_engine.cpp): lookahead 2W + 8, base block 64.
  engine::RelaxedConvolution conv(
      static_cast<std::size_t>(2 * grid.half_width + 8), 64,
      [&](std::size_t first, std::span<double> value, std::span<double> slope) {
        engine::response_pair_samples(modes, first, value, slope);
      });
  // Cells like the engine's: an impulse spread every ~3 cells, here a fixed pseudo-random train.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  double checksum = 0;
  for (std::size_t k = 0; k < cells; ++k) {
    conv.push(u(rng));
    checksum += conv.output(0, k + 1);
    if ((k & (k - 1)) == 0 && k >= (std::size_t{1} << 20)) {
      std::printf("  %zu cells: peak %.2f GB, %.0f s\n", k, peak_rss_gb(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      std::fflush(stdout);
    }
  }
  std::printf("%zu cells (N ~ %.2e for this n): peak RSS %.2f GB, %.0f s (checksum %.3g)\n", cells,
              2.55 * static_cast<double>(n), peak_rss_gb(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              checksum);
}

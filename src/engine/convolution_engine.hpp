#pragma once
// The convolution engine's grid (convolution_engine.cpp): sigma and W fixed, h from omega_max.
namespace restitution {
struct Spectrum;
}

namespace restitution::engine {

struct ConvolutionGrid {
  // sigma = 2, W = 20: the kernel's tone error is ~1e-14 (docs/numerics.md measures W and sigma).
  double sigma = 2.0;
  int half_width = 20;
  double omega_max = 0, h = 0;  // h = pi / (sigma omega_max)
};
ConvolutionGrid convolution_grid(const Spectrum& spectrum);

}  // namespace restitution::engine

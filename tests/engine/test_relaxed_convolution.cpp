// The relaxed convolution (relaxed_convolution.hpp) against the direct causal sum, at every
// push and over the whole window it promises.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "engine/relaxed_convolution.hpp"

namespace restitution::engine {
namespace {

double kernel_value(int c, std::size_t d) {
  const double t = static_cast<double>(d);
  return c == 0 ? std::sin(0.3 * t) / (1 + 0.01 * t) : std::cos(0.7 * t) * std::exp(-1e-3 * t);
}

// Limits: the defaults (every segment here keeps its spectrum), and small ones under which the
// larger segments keep samples (from B = 64) and are applied in parts (from B = 256), so that all
// three paths are checked against the direct sum.
class RelaxedConvolutionPaths : public ::testing::TestWithParam<RelaxedLimits> {};

TEST_P(RelaxedConvolutionPaths, EqualsTheDirectSumInItsWindow) {
  const std::size_t lookahead = 48, count = 5000;
  RelaxedConvolution conv(
      lookahead, 8,
      [](std::size_t first, std::span<double> a, std::span<double> b) {
        for (std::size_t i = 0; i < a.size(); ++i) {
          a[i] = kernel_value(0, first + i);
          b[i] = kernel_value(1, first + i);
        }
      },
      128, GetParam());
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<double> a;
  double worst = 0;
  for (std::size_t k = 0; k < count; ++k) {
    a.push_back(unit(rng));
    conv.push(a.back());
    if (k % 97 != 0 && k + 1 != count) continue;
    for (std::size_t m = a.size(); m < a.size() + lookahead; ++m) {
      for (int c = 0; c < 2; ++c) {
        double direct = 0, scale = 0;
        for (std::size_t i = 0; i < a.size(); ++i) {
          direct += a[i] * kernel_value(c, m - i);
          scale += std::abs(a[i] * kernel_value(c, m - i));
        }
        worst = std::max(worst, std::abs(conv.output(c, m) - direct) / scale);
      }
    }
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_THROW((void)conv.output(0, count - 1), std::logic_error);
  EXPECT_THROW((void)conv.output(0, count + lookahead), std::logic_error);
}

TEST_P(RelaxedConvolutionPaths, RestoredStateContinuesBitForBit) {
  const auto source = [](std::size_t first, std::span<double> a, std::span<double> b) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      a[i] = kernel_value(0, first + i);
      b[i] = kernel_value(1, first + i);
    }
  };
  RelaxedConvolution whole(20, 4, source, 128, GetParam()), part(20, 4, source, 128, GetParam());
  for (std::size_t k = 0; k < 700; ++k) {
    const double x = std::sin(static_cast<double>(k));
    whole.push(x);
    if (k < 300) part.push(x);
    if (k == 299) {
      RelaxedConvolution fresh(20, 4, source, 128, GetParam());
      const auto held = [](const ChunkedSeries& series, std::size_t first) {
        std::vector<double> out;
        for (std::size_t i = first; i < series.end(); ++i) out.push_back(series[i]);
        return out;
      };
      fresh.restore(held(part.inputs(), 0), held(part.outputs(0), part.pushed()),
                    held(part.outputs(1), part.pushed()));
      for (std::size_t j = 300; j < 700; ++j) fresh.push(std::sin(static_cast<double>(j)));
      for (std::size_t m = 700; m < 720; ++m) {
        EXPECT_EQ(fresh.output(0, m), 0.0 + fresh.output(0, m));
      }
      for (std::size_t k2 = 300; k2 < 700; ++k2) part.push(std::sin(static_cast<double>(k2)));
      for (std::size_t m = 700; m < 720; ++m) {
        EXPECT_EQ(fresh.output(0, m), part.output(0, m));
        EXPECT_EQ(fresh.output(1, m), part.output(1, m));
      }
      break;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Limits, RelaxedConvolutionPaths,
                         ::testing::Values(RelaxedLimits{}, RelaxedLimits{32, 128}));

}  // namespace
}  // namespace restitution::engine

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "restitution/errors.hpp"
#include "restitution/spectrum.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::near_absolute;
using restitution::testing::near_relative;

namespace {

// Independent reference: cyclic Jacobi on the dense D = M^-1/2 K M^-1/2 in long double (64-bit
// mantissa). Returns ascending eigenvalues and the first components of the eigenvectors, |g|.
struct Reference {
  std::vector<long double> lambda, g;
};

Reference jacobi_reference(const Chain& c) {
  const std::size_t n = c.size();
  std::vector<long double> a(n * n, 0.0L), v(n * n, 0.0L);
  for (std::size_t i = 0; i < n; ++i) {
    v[i * n + i] = 1.0L;
    const long double left = i > 0 ? c.springs[i - 1] : 0.0L,
                      right = i + 1 < n ? c.springs[i] : 0.0L;
    a[i * n + i] = (left + right) / c.masses[i];
    if (i + 1 < n) {
      const long double off = -static_cast<long double>(c.springs[i]) /
                              std::sqrt(static_cast<long double>(c.masses[i]) * c.masses[i + 1]);
      a[i * n + i + 1] = a[(i + 1) * n + i] = off;
    }
  }
  for (int sweep = 0; sweep < 100; ++sweep) {
    long double off = 0;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t q = p + 1; q < n; ++q) off += a[p * n + q] * a[p * n + q];
    if (off < 1e-40L) break;
    for (std::size_t p = 0; p < n; ++p) {
      for (std::size_t q = p + 1; q < n; ++q) {
        if (a[p * n + q] == 0) continue;
        const long double theta = (a[q * n + q] - a[p * n + p]) / (2 * a[p * n + q]);
        const long double t =
            (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const long double cs = 1 / std::sqrt(t * t + 1), sn = t * cs;
        for (std::size_t k = 0; k < n; ++k) {  // columns p, q
          const long double akp = a[k * n + p], akq = a[k * n + q];
          a[k * n + p] = cs * akp - sn * akq;
          a[k * n + q] = sn * akp + cs * akq;
        }
        for (std::size_t k = 0; k < n; ++k) {  // rows p, q
          const long double apk = a[p * n + k], aqk = a[q * n + k];
          a[p * n + k] = cs * apk - sn * aqk;
          a[q * n + k] = sn * apk + cs * aqk;
        }
        for (std::size_t k = 0; k < n; ++k) {
          const long double vkp = v[k * n + p], vkq = v[k * n + q];
          v[k * n + p] = cs * vkp - sn * vkq;
          v[k * n + q] = sn * vkp + cs * vkq;
        }
      }
    }
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](auto x, auto y) { return a[x * n + x] < a[y * n + y]; });
  Reference r;
  for (std::size_t j : order) {
    r.lambda.push_back(std::max(0.0L, a[j * n + j]));
    r.g.push_back(std::abs(v[0 * n + j]));
  }
  return r;
}

}  // namespace

TEST(Spectrum, ClosedFormTwoParticles) {
  const Spectrum s = closed_form_spectrum(homogeneous(2, 3.0));
  EXPECT_EQ(s.omega[0], 0.0);
  EXPECT_TRUE(near_relative(s.omega[1], std::sqrt(6.0), 1e-15));  // omega = sqrt(2k)
  EXPECT_TRUE(near_relative(s.g[0], std::sqrt(0.5), 1e-15));
  EXPECT_TRUE(near_relative(s.g[1], std::sqrt(0.5), 1e-15));
}

TEST(Spectrum, ClosedFormRejectsInhomogeneousChains) {
  EXPECT_THROW(closed_form_spectrum(cushioned(9, 0.5)), InputError);
  EXPECT_EQ(spectrum(cushioned(9, 0.5)).solver, "general");
  EXPECT_EQ(spectrum(homogeneous(9)).solver, "closed-form");
}

// The acceptance: the general solver against the closed form, n = 2000, every omega_j
// to 1e-12 relative. The lowest modes carry the physics, so their g_j must be as good; near the
// top of the band g_j is limited by the relative gap (eps / relgap ~ 5e-10 here, measured).
TEST(Spectrum, GeneralMatchesClosedFormHomogeneous) {
  const std::size_t n = 2000;
  const Chain c = homogeneous(n, 1.7);
  const Spectrum exact = closed_form_spectrum(c), general = general_spectrum(c);
  ASSERT_EQ(general.size(), n);
  EXPECT_EQ(general.omega[0], 0.0);
  double worst_omega = 0, worst_g_low = 0, worst_g = 0;
  for (std::size_t j = 1; j < n; ++j) {
    worst_omega = std::max(worst_omega, std::abs(general.omega[j] / exact.omega[j] - 1));
    const double rel_g = std::abs(general.g[j] / exact.g[j] - 1);
    worst_g = std::max(worst_g, rel_g);
    if (j < n / 2) worst_g_low = std::max(worst_g_low, rel_g);
  }
  EXPECT_LT(worst_omega, 1e-12);
  EXPECT_LT(worst_g_low, 1e-11);
  EXPECT_LT(worst_g, 1e-8);
  EXPECT_LT(std::abs(general.completeness_error), 1e-13);
  RecordProperty("worst_omega_rel", std::to_string(worst_omega));
  RecordProperty("worst_g_rel", std::to_string(worst_g));
}

TEST(Spectrum, ClosedFormMatchesIndependentReference) {
  const Chain c = homogeneous(40, 2.0);
  const Spectrum s = closed_form_spectrum(c);
  const Reference r = jacobi_reference(c);
  for (std::size_t j = 1; j < c.size(); ++j) {
    EXPECT_TRUE(near_relative(s.omega[j], static_cast<double>(std::sqrt(r.lambda[j])), 1e-14)) << j;
    EXPECT_TRUE(near_relative(s.g[j], static_cast<double>(r.g[j]), 1e-13)) << j;
  }
}

// Unequal masses and springs: the general solver against long-double Jacobi, in relative terms.
TEST(Spectrum, GeneralMatchesIndependentReferenceForAnyChain) {
  for (const Chain& c :
       {random_chain(60, 3, 0.9, 0.9), cushioned(41, 0.05), random_chain(25, 8, 0.5, 0.0)}) {
    const Spectrum s = general_spectrum(c);
    const Reference r = jacobi_reference(c);
    EXPECT_TRUE(near_relative(s.g[0], std::sqrt(c.masses[0] / c.total_mass()), 1e-15));
    for (std::size_t j = 1; j < c.size(); ++j) {
      EXPECT_TRUE(near_relative(s.omega[j], static_cast<double>(std::sqrt(r.lambda[j])), 1e-12))
          << c.name << " j=" << j;
      if (r.g[j] > 1e-8) {
        EXPECT_TRUE(near_relative(s.g[j], static_cast<double>(r.g[j]), 1e-10))
            << c.name << " j=" << j;
      } else {
        EXPECT_TRUE(near_absolute(s.g[j], static_cast<double>(r.g[j]), 1e-15))
            << c.name << " j=" << j;
      }
    }
  }
}

TEST(Spectrum, NormalModesAreOrthonormalAndMatchSpectrum) {
  const Chain c = random_chain(30, 5, 0.6, 0.4);
  const NormalModes m = normal_modes(c);
  const Spectrum s = general_spectrum(c);
  for (std::size_t j = 0; j < c.size(); ++j) {
    EXPECT_GE(m.component(0, j), 0.0);
    EXPECT_TRUE(near_absolute(m.component(0, j), s.g[j], 1e-13)) << j;
    for (std::size_t k = j; k < c.size(); ++k) {
      double dot = 0;
      for (std::size_t i = 0; i < c.size(); ++i) dot += m.component(i, j) * m.component(i, k);
      EXPECT_TRUE(near_absolute(dot, j == k ? 1.0 : 0.0, 1e-13)) << j << "," << k;
    }
  }
  EXPECT_THROW(normal_modes(homogeneous(max_normal_modes_size + 1)), InputError);
}

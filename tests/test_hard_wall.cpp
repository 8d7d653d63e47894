// The hard-wall engine against closed forms, the paper's numbers, conservation laws and an
// extended-precision run of the same mapping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

#include "restitution/collide.hpp"
#include "restitution/errors.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/perturbation.hpp"
#include "restitution/recorders.hpp"
#include "restitution/soft_wall.hpp"
#include "restitution/thermal.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::fitted_power;
using restitution::testing::near_absolute;
using restitution::testing::near_relative;

namespace {
HardWallResult run(const Chain& c, double velocity = 1.0) {
  HardWallOptions o;
  o.velocity = velocity;
  return hard_wall(c, spectrum(c), o);
}
}  // namespace

// n = 2 (docs/numerics.md): one internal mode omega = sqrt(2k); eta = 1 exactly, f = 2, dt =
// pi/sqrt(2k).
TEST(HardWall, TwoParticlesClosedForm) {
  for (double k : {1.0, 3.7, 0.01}) {
    const HardWallResult r = run(homogeneous(2, k));
    EXPECT_EQ(r.collisions, 2u) << k;
    EXPECT_TRUE(near_absolute(r.eta, 1.0, 1e-13)) << k;
    EXPECT_TRUE(near_relative(r.contact_time, std::numbers::pi / std::sqrt(2 * k), 1e-13)) << k;
    EXPECT_EQ(r.stop_reason, StopReason::receded);
  }
}

// Dimensional analysis (paper Sec. III): eta of the homogeneous chain depends on n only; times
// scale as sqrt(m/k) and do not depend on v_c.
TEST(HardWall, HomogeneousEtaIndependentOfSpringAndSpeed) {
  const HardWallResult base = run(homogeneous(50, 1.0));
  for (auto [k, v] : {std::pair{7.3, 1.0}, std::pair{1.0, 0.37}, std::pair{0.2, 5.0}}) {
    const HardWallResult r = run(homogeneous(50, k), v);
    EXPECT_EQ(r.collisions, base.collisions);
    EXPECT_TRUE(near_relative(r.eta, base.eta, 1e-13)) << "k=" << k << " v=" << v;
    EXPECT_TRUE(near_relative(r.contact_time * std::sqrt(k), base.contact_time, 1e-12));
    EXPECT_TRUE(near_relative(r.lambda, base.lambda, 1e-12));
    EXPECT_TRUE(near_relative(r.kappa, base.kappa, 1e-12));
  }
}

TEST(HardWall, PaperCollisionCounts) {
  EXPECT_EQ(run(homogeneous(9, 8.0)).collisions, 8u);  // Fig. 4: p = 0 .. f = 8
  EXPECT_EQ(run(cushioned(33, 0.2)).collisions, 24u);  // Fig. 9: p = 1 .. 24
}

// Paper Sec. III: lambda = 2.2995, kappa = 1.1498 (n -> infinity), f ~ 0.8697 n, T ~ 2n sqrt(m/k).
// Measured: n = 200 gives lambda = 2.299551, kappa = 1.149766; n = 1000 and 10^4 give 2.299541,
// 1.149770. So 4 significant digits at n = 200, and the paper's 4 decimals by n = 1000.
TEST(HardWall, HomogeneousPlateauAtN200) {
  const HardWallResult r = run(homogeneous(200, 1.0));
  EXPECT_TRUE(near_absolute(r.lambda, 2.2995, 1e-4));
  EXPECT_TRUE(near_absolute(r.kappa, 1.1498, 1e-4));
  EXPECT_TRUE(near_absolute(static_cast<double>(r.collisions) / 200.0, 0.87, 0.01));
  EXPECT_TRUE(near_absolute(r.contact_time / 200.0, 2.0, 0.01));
  EXPECT_TRUE(near_absolute(r.lambda / r.kappa, 2.0, 1e-3));  // impulse argument, paper Eq. 16
  const HardWallResult large = run(homogeneous(1000, 1.0));
  EXPECT_TRUE(near_absolute(large.lambda, 2.2995, 5e-5));
  EXPECT_TRUE(near_absolute(large.kappa, 1.1498, 5e-5));
}

TEST(HardWall, EnergyConserved) {
  for (const Chain& c : {homogeneous(1000, 1.0), cushioned(101, 0.1),
                         random_chain(300, 4, 0.5, 0.5), random_chain(64, 9, 0.9, 0.9)}) {
    const HardWallResult r = run(c);
    EXPECT_LT(r.energy_error, 1e-12) << c.name;
    EXPECT_EQ(r.stop_reason, StopReason::receded) << c.name;
  }
}

// Impulse balance M (V_after + v_c) = sum_p 2 m_1 v_p, with V_after taken from the energy left
// in the internal modes (independent of how the engine accumulates V).
TEST(HardWall, ImpulseBalance) {
  for (const Chain& c :
       {homogeneous(300, 2.0), cushioned(33, 0.2), random_chain(80, 2, 0.7, 0.6)}) {
    FinalModeRecorder final_modes;
    const double velocity = 0.8;
    HardWallOptions o;
    o.velocity = velocity;
    const HardWallResult r = hard_wall(c, spectrum(c), o, &final_modes);
    const double mass = c.total_mass();
    const double e0 = mass * velocity * velocity / 2;
    const double internal =
        std::accumulate(final_modes.energies().begin() + 1, final_modes.energies().end(), 0.0);
    const double v_after = std::sqrt(2 * (e0 - internal) / mass);
    double impulse = 0;
    for (double v : r.impact_speeds) impulse += 2 * c.masses[0] * v;
    EXPECT_TRUE(near_relative(mass * (v_after + velocity), impulse, 1e-12)) << c.name;
    EXPECT_TRUE(near_relative(r.cm_velocity, v_after, 1e-12)) << c.name;
    EXPECT_TRUE(near_relative(r.eta, (v_after / velocity) * (v_after / velocity), 1e-12)) << c.name;
  }
}

// The same mapping carried entirely in long double (64-bit mantissa, reference search): the
// double engine's eta must agree to ~13 digits. Measured at n = 1000 (CLI build, seven velocities
// 0.45 .. 3.1, which leave eta unchanged): the fast path 0.4 .. 1.6e-13 above the long-double
// run, before and after the fused kick-and-model pass (which moved velocity 1 from 5e-14 to
// 1.6e-13, this test's build 1.7e-13), hence 3e-13 there; n = 9 and 33 agree to ~1e-15, cushioned(201,
// 0.2) to 3.9e-14 in the release build (an AVX2 host) and 1.0e-13 in the sanitizer build, whose
// instrumentation changes how the mode sums vectorise and so their rounding: make test-sanitize
// skips this test (it checks the digits of the release build, as tests/golden its bits). The
// contact time (last impact minus first) of cushioned(201, 0.2), 156 impacts, is the most
// sensitive figure here: double vs long double measured 3.4e-14 .. 2.6e-13 relative with the
// spectra of the two general solvers and the two builds (library, test), so it gets 1e-12.
TEST(HardWall, AgreesWithExtendedPrecisionRun) {
  for (const Chain& c :
       {homogeneous(9, 8.0), homogeneous(1000, 1.0), cushioned(33, 0.2), cushioned(201, 0.2)}) {
    const Spectrum s = spectrum(c);
    HardWallOptions reference;
    reference.reference = true;
    reference.precision = Precision::extended;
    const HardWallResult d = hard_wall(c, s), ld = hard_wall(c, s, reference);
    EXPECT_EQ(d.collisions, ld.collisions) << c.name;
    EXPECT_TRUE(near_absolute(d.eta, ld.eta, c.size() >= 1000 ? 3e-13 : 1e-13)) << c.name;
    EXPECT_TRUE(near_relative(d.contact_time, ld.contact_time, 1e-12)) << c.name;
  }
}

// Without the long-double head the eta error grows like eps n^1.4 (measured 4.4e-13 at n = 1000,
// 6e-12 at 10^4): the reason the head exists. This guards against it silently doing nothing.
TEST(HardWall, ExtendedHeadMattersAtLargeN) {
  const Chain c = homogeneous(1000, 1.0);
  const Spectrum s = spectrum(c);
  HardWallOptions reference;
  reference.reference = true;
  HardWallOptions no_head = reference, head = reference;
  reference.precision = Precision::extended;
  const double truth = hard_wall(c, s, reference).eta;
  no_head.extended_modes = 0;
  head.extended_modes = 16;
  const double plain = hard_wall(c, s, no_head).eta;
  const double headed = hard_wall(c, s, head).eta;
  EXPECT_LT(std::abs(headed - truth), 0.2 * std::abs(plain - truth))
      << "headed " << headed << " plain " << plain << " reference " << truth;
}

// The two spectra themselves move eta by 8.2e-13 at n = 500 (the long-double runs on them:
// 0.9882931119851841 and 0.9882931119843661); the double runs add rounding-level noise of a few
// 1e-13 (this test's build: 1.04e-12 apart, the CLI's 8.2e-13), hence 2e-12.
TEST(HardWall, GeneralSpectrumGivesTheSameEta) {
  const Chain c = homogeneous(500, 1.0);
  const HardWallResult a = hard_wall(c, closed_form_spectrum(c));
  const HardWallResult b = hard_wall(c, general_spectrum(c));
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_TRUE(near_absolute(a.eta, b.eta, 2e-12));
}

// A spectrum of another chain of the same size gave a wrong eta without a word: every entry point
// that takes a spectrum checks it (check_spectrum(), O(n)), whatever solver made it.
TEST(HardWall, RefusesTheSpectrumOfAnotherChain) {
  const auto refusal = [](const auto& call) {
    try {
      call();
    } catch (const InputError& e) {
      return e.field() + ": " + e.message().substr(0, 29);
    }
    return std::string("accepted");
  };
  const std::string refused = "spectrum: does not belong to this chain";
  for (const Chain& c : {cushioned(33, 0.2), random_chain(40, 5, 0.5, 0.3), homogeneous(30)}) {
    Chain heavier_end = c, stiffer = c;
    heavier_end.masses.back() *= 1.01;
    for (double& k : stiffer.springs) k *= 1.0 + 1e-7;
    std::vector<Chain> others{reversed(c), heavier_end, stiffer};
    if (!c.homogeneous()) others.push_back(random_chain(c.size(), 99, 0.5, 0.3));
    for (const Chain& other : others) {
      for (SpectrumSolver solver : {SpectrumSolver::automatic, SpectrumSolver::lapack}) {
        const Spectrum wrong = spectrum(other, solver);
        if (other.masses == c.masses && other.springs == c.springs) continue;  // a symmetric c
        EXPECT_EQ(refusal([&] { hard_wall(c, wrong); }), refused) << c.name << " " << other.name;
        EXPECT_EQ(refusal([&] { hard_wall_thermal(c, wrong, 1.0, 0.1, 1); }), refused);
        SoftWallOptions soft;
        soft.zeta = 1.0;
        EXPECT_EQ(refusal([&] { soft_wall(c, wrong, soft); }), refused);
        EXPECT_EQ(refusal([&] { soft_wall_thermal(c, wrong, 1.0, 1.0, 0.1, 1); }), refused);
        EXPECT_EQ(refusal([&] { harmonic_well(c, wrong, 1e-3); }), refused);
        EXPECT_EQ(refusal([&] { perturbation_theory(c, wrong, 1e-3); }), refused);
      }
    }
    // The chain's own, from every solver, in any units.
    for (SpectrumSolver solver :
         {SpectrumSolver::automatic, SpectrumSolver::general, SpectrumSolver::lapack}) {
      EXPECT_NO_THROW(check_spectrum(c, spectrum(c, solver))) << c.name;
    }
    Chain extreme = c;
    for (double& k : extreme.springs) k *= 1e280;
    for (double& m : extreme.masses) m *= 1e-20;
    EXPECT_NO_THROW(check_spectrum(extreme, spectrum(extreme))) << c.name;
    EXPECT_EQ(refusal([&] { check_spectrum(extreme, spectrum(c)); }), refused);
  }
  // Sizes, and a spectrum that is no spectrum.
  const Chain c = homogeneous(10);
  EXPECT_EQ(refusal([&] { hard_wall(c, spectrum(homogeneous(11))); }), refused);
  Spectrum swapped = spectrum(c);
  std::swap(swapped.g[0], swapped.g[1]);
  EXPECT_EQ(refusal([&] { check_spectrum(c, swapped); }), refused);
  Spectrum unsorted = spectrum(c);
  std::reverse(unsorted.omega.begin(), unsorted.omega.end());
  EXPECT_EQ(refusal([&] { check_spectrum(c, unsorted); }), refused);
}

TEST(HardWall, DeterministicRunToRun) {
  const Chain c = random_chain(500, 3, 0.5, 0.2);
  const Spectrum s = spectrum(c);
  const HardWallResult a = hard_wall(c, s), b = hard_wall(c, s);
  EXPECT_EQ(a.eta, b.eta);  // bit-identical
  EXPECT_EQ(a.impact_times, b.impact_times);
}

TEST(HardWall, StopsAtMaxImpactsAndSaysSo) {
  HardWallOptions o;
  o.max_impacts = 5;
  const Chain c = homogeneous(100);
  const HardWallResult r = hard_wall(c, spectrum(c), o);
  EXPECT_EQ(r.collisions, 5u);
  EXPECT_EQ(r.stop_reason, StopReason::max_impacts);
  EXPECT_STREQ(to_string(r.stop_reason), "max_impacts");
}

TEST(HardWall, CushionedChainLosesEnergyHomogeneousDoesNot) {
  // Paper Secs. III-IV: 1 - eta falls with n for the homogeneous chain; the cushion keeps eta
  // well below 1 (Fig. 7).
  EXPECT_GT(run(homogeneous(400)).eta, run(homogeneous(50)).eta);
  EXPECT_LT(run(cushioned(401, 0.2)).eta, 0.9);
}

// An independent method: velocity-Verlet molecular dynamics written here, in particle
// coordinates. The wall impact is located inside the step (the step is cut where the Verlet
// position x_1 + s v_1 + s^2 a_1 / 2 reaches 0, then v_1 flips), which keeps the integrator second
// order. The test fits that order against the exact engine: if the engine's eta were off by
// delta, the MD errors would level off at delta and the fitted order would collapse.
namespace {

struct VerletRun {
  double eta = 0;
  std::size_t reflections = 0;
};

VerletRun velocity_verlet(const Chain& c, double dt, double t_end, double velocity = 1.0) {
  const std::size_t n = c.size();
  std::vector<double> x(n), v(n, -velocity), a(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<double>(i) * c.spacing;
  auto accelerations = [&] {
    for (double& ai : a) ai = 0.0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double f = c.springs[i] * (x[i + 1] - x[i] - c.spacing);  // tension pulls i right
      a[i] += f / c.masses[i];
      a[i + 1] -= f / c.masses[i + 1];
    }
  };
  auto step = [&](double h) {
    for (std::size_t i = 0; i < n; ++i) v[i] += 0.5 * h * a[i];
    for (std::size_t i = 0; i < n; ++i) x[i] += h * v[i];
    accelerations();
    for (std::size_t i = 0; i < n; ++i) v[i] += 0.5 * h * a[i];
  };
  VerletRun out;
  accelerations();
  for (double t = 0; t < t_end;) {
    auto x1 = [&](double s) {
      return x[0] + s * v[0] + 0.5 * s * s * a[0];
    };  // Verlet's x_1 after s
    if (x1(dt) < 0) {
      double lo = 0, hi = dt;  // one crossing in [0, dt]: x1(0) >= 0 > x1(dt)
      for (int it = 0; it < 80; ++it) {
        const double mid = (lo + hi) / 2;
        (x1(mid) >= 0 ? lo : hi) = mid;
      }
      step(lo);
      t += lo;
      v[0] = -v[0];
      ++out.reflections;
    } else {
      step(dt);
      t += dt;
    }
  }
  double momentum = 0;
  for (std::size_t i = 0; i < n; ++i) momentum += c.masses[i] * v[i];
  const double cm_velocity = momentum / c.total_mass();
  out.eta = cm_velocity * cm_velocity / (velocity * velocity);
  return out;
}

}  // namespace

TEST(HardWall, IndependentVerletConvergesToItAtSecondOrder) {
  // Homogeneous, cushioned and unequal-mass chains.
  for (const Chain& c : {homogeneous(9, 8.0), homogeneous(20, 1.0), cushioned(15, 0.3),
                         random_chain(12, 21, 0.4, 0.5)}) {
    const HardWallResult exact = hard_wall(c, spectrum(c));
    const double t_end = exact.contact_time * 1.3 + 5.0;  // well after the last impact
    double k_max = 0, m_min = 1e300;
    for (double k : c.springs) k_max = std::max(k_max, k);
    for (double m : c.masses) m_min = std::min(m_min, m);
    std::vector<double> steps, errors;
    for (int level = 0; level < 4; ++level) {
      const double dt = 4e-3 * std::sqrt(m_min / k_max) / std::pow(2.0, level);
      const VerletRun run = velocity_verlet(c, dt, t_end);
      EXPECT_EQ(run.reflections, exact.collisions) << c.name << " dt=" << dt;
      steps.push_back(dt);
      errors.push_back(std::abs(run.eta - exact.eta));
    }
    const double order = fitted_power(steps, errors);
    EXPECT_NEAR(order, 2.0, 0.15) << c.name << ": errors " << errors[0] << " .. " << errors[3];
    EXPECT_LT(errors.back(), 2e-6) << c.name;
  }
}

// An independent method: velocity-Verlet molecular dynamics written here, in particle
// coordinates. The wall impact is located inside the step (the step is cut where the Verlet
// position x_1 + s v_1 + s^2 a_1 / 2 reaches 0, then v_1 flips), which keeps the integrator second
// order. The test fits that order against the exact engine: if the engine's eta were off by
// delta, the MD errors would level off at delta and the fitted order would collapse.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "restitution/hard_wall.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::fitted_power;

namespace {

struct MdResult {
  double eta = 0;
  std::size_t reflections = 0;
};

MdResult velocity_verlet(const Chain& c, double dt, double t_end, double velocity = 1.0) {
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
  MdResult out;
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

TEST(MdCrossCheck, VelocityVerletConvergesToTheEngineAtSecondOrder) {
  // Homogeneous, cushioned and unequal-mass chains.
  for (const Chain& c : {homogeneous(9, 8.0), homogeneous(20, 1.0), cushioned(15, 0.3),
                         random_chain(12, 21, 0.4, 0.5)}) {
    const HardWallResult exact = run_hard_wall(c, spectrum(c));
    const double t_end = exact.contact_time * 1.3 + 5.0;  // well after the last impact
    double k_max = 0, m_min = 1e300;
    for (double k : c.springs) k_max = std::max(k_max, k);
    for (double m : c.masses) m_min = std::min(m_min, m);
    std::vector<double> steps, errors;
    for (int level = 0; level < 4; ++level) {
      const double dt = 4e-3 * std::sqrt(m_min / k_max) / std::pow(2.0, level);
      const MdResult md = velocity_verlet(c, dt, t_end);
      EXPECT_EQ(md.reflections, exact.collisions) << c.name << " dt=" << dt;
      steps.push_back(dt);
      errors.push_back(std::abs(md.eta - exact.eta));
    }
    const double order = fitted_power(steps, errors);
    EXPECT_NEAR(order, 2.0, 0.15) << c.name << ": errors " << errors[0] << " .. " << errors[3];
    EXPECT_LT(errors.back(), 2e-6) << c.name;
  }
}

// The MD module (md.hpp) against the exact engines: the paper's energy claim, fitted orders of
// convergence for each integrator and impact rule, soft walls, the end-of-contact proof, a
// plugged-in anharmonic bond and the observer's interrupt.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/md_integration.hpp"
#include "restitution/errors.hpp"
#include "restitution/exact.hpp"
#include "restitution/md.hpp"
#include "restitution/soft_wall.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::fitted_power;
using restitution::testing::near_absolute;
using restitution::testing::near_relative;

namespace {

// |eta_md - eta_exact| over dt halvings from dt0, and the fitted order.
struct Convergence {
  std::vector<double> steps, errors;
  double order = 0;
};

Convergence convergence(const Chain& c, MdOptions o, double exact, double dt0, int levels) {
  Convergence out;
  for (int level = 0; level < levels; ++level) {
    o.dt = dt0 / std::pow(2.0, level);
    const MdResult r = md(c, o);
    out.steps.push_back(o.dt);
    out.errors.push_back(std::abs(r.eta - exact));
  }
  out.order = fitted_power(out.steps, out.errors);
  return out;
}

std::string describe(const Convergence& c) {
  std::string s;
  for (double e : c.errors) s += std::to_string(e) + " ";
  return s + "order " + std::to_string(c.order);
}

using FpuBond = engine::FpuBetaBond;

}  // namespace

// Paper Sec. II: Euler-Cromer with dt = 0.001 sqrt(m/k) keeps the energy within 0.05% for n = 100.
TEST(Md, PaperEnergyClaimEulerCromer) {
  const Chain c = homogeneous(100, 1.0);
  MdOptions o;
  o.integrator = Integrator::euler_cromer;
  const MdResult r = md(c, o);
  EXPECT_EQ(r.dt, 0.001);
  EXPECT_LT(r.energy_drift, 5e-4);
  EXPECT_GT(r.energy_drift, 1e-6);  // it is a real, first-order drift (measured 8.2e-5)
  EXPECT_EQ(r.stop_reason, StopReason::receded);
  RecordProperty("energy_drift", std::to_string(r.energy_drift));
}

// Fitted orders with the hard wall: located impacts keep each integrator's order; the paper's
// step-end reflection is first order with an erratic constant.
TEST(Md, HardWallConvergenceOrders) {
  for (const Chain& c :
       {homogeneous(20, 1.0), cushioned(15, 0.3), random_chain(12, 21, 0.4, 0.5)}) {
    const double exact = exact_eta(c, WallKind::hard, 0.0, 1.0).eta;
    // Steps from 4x down to 1/4 of the paper's 0.001 sqrt(m/k): the asymptotic range (coarser,
    // located Euler-Cromer is still pre-asymptotic on the cushioned chain).
    MdOptions o;
    const double dt0 = 4.0 * default_md_step(c, o);
    o.integrator = Integrator::velocity_verlet;
    o.impact = ImpactRule::located;
    const Convergence vv = convergence(c, o, exact, dt0, 5);
    EXPECT_NEAR(vv.order, 2.0, 0.1) << c.name << " VV located: " << describe(vv);
    EXPECT_LT(vv.errors.back(), 1e-7) << c.name;  // agreement as dt -> 0
    o.integrator = Integrator::euler_cromer;
    const Convergence ec = convergence(c, o, exact, dt0 / 4, 5);
    EXPECT_NEAR(ec.order, 1.0, 0.1) << c.name << " EC located: " << describe(ec);
    o.impact = ImpactRule::step_end;
    const Convergence paper = convergence(c, o, exact, 2 * dt0, 7);
    EXPECT_GT(paper.order, 0.6) << c.name << " EC step-end: " << describe(paper);
    EXPECT_LT(paper.order, 1.5) << c.name << " EC step-end: " << describe(paper);
  }
}

// Soft walls: Verlet converges to the exact piecewise-normal-mode solution (one-sided) and the
// exact harmonic well, at second order.
TEST(Md, SoftWallsConvergeToTheExactSolvers) {
  struct Case {
    Chain chain;
    WallKind wall;
    double zeta;
  };
  for (const Case& k : {Case{homogeneous(9, 8.0), WallKind::soft, 10.0},
                        Case{cushioned(15, 0.3), WallKind::soft, 2.0},
                        Case{random_chain(12, 21, 0.4, 0.5), WallKind::soft, 0.5},
                        Case{homogeneous(20, 1.0), WallKind::soft, 100.0},
                        Case{homogeneous(5, 1.0), WallKind::well, 0.05},
                        Case{random_chain(8, 2, 0.5, 0.5), WallKind::well, 0.2}}) {
    const ExactResult exact = exact_eta(k.chain, k.wall, k.zeta, 1.0);
    MdOptions o;
    o.wall = k.wall;
    o.zeta = k.zeta;
    const double dt0 = 4.0 * default_md_step(k.chain, o);
    const Convergence vv = convergence(k.chain, o, exact.eta, dt0, 4);
    EXPECT_NEAR(vv.order, 2.0, 0.25) << k.chain.name << " zeta " << k.zeta << ": " << describe(vv);
    EXPECT_LT(vv.errors.back(), 1e-6) << k.chain.name;
    if (k.wall == WallKind::soft) {
      o.dt = dt0 / 8;
      EXPECT_EQ(md(k.chain, o).collisions, exact.collisions) << k.chain.name;
    }
  }
}

// The end is proved from the state, soon after the last contact.
TEST(Md, EndIsReadOffTheState) {
  const Chain c = cushioned(33, 0.2);
  const MdResult r = md(c, {});
  EXPECT_EQ(r.stop_reason, StopReason::receded);
  EXPECT_EQ(r.collisions, 24u);
  EXPECT_LT(r.end_time, r.contact_time + 20.0);
  // Giving up early is reported, not hidden.
  MdOptions short_run;
  short_run.duration = 5.0;
  EXPECT_EQ(md(c, short_run).stop_reason, StopReason::horizon);
}

TEST(Md, ComplianceMatchesTheSpectrum) {
  for (const Chain& c :
       {homogeneous(2, 3.0), homogeneous(40, 1.0), random_chain(30, 7, 0.8, 0.8)}) {
    const Spectrum s = general_spectrum(c);
    long double sum = 0;
    for (std::size_t j = 1; j < s.size(); ++j) sum += s.g[j] * s.g[j] / (s.omega[j] * s.omega[j]);
    EXPECT_TRUE(near_relative(first_particle_compliance(c), static_cast<double>(sum), 1e-12))
        << c.name;
  }
  EXPECT_TRUE(
      near_relative(first_particle_compliance(homogeneous(2, 3.0)), 1.0 / 12.0, 1e-15));  // 1/(4k)
}

// A new force law is a small evaluator: FPU-beta with beta = 0 is the harmonic chain, proved over
// by the nonlinear bonds' own bound; with beta > 0 Verlet's energy error is O(dt^2).
TEST(Md, PluggableBond) {
  const Chain c = homogeneous(16, 1.0);
  MdOptions o;
  const MdResult harmonic =
      engine::run_md(c, engine::HarmonicBond{c.springs.data()}, engine::resolved(c, o), nullptr);
  const MdResult zero_beta =
      engine::run_md(c, FpuBond{c.springs.data(), 0.0}, engine::resolved(c, o), nullptr);
  EXPECT_TRUE(near_relative(zero_beta.eta, harmonic.eta, 1e-12));
  EXPECT_EQ(zero_beta.collisions, harmonic.collisions);
  EXPECT_EQ(zero_beta.stop_reason, StopReason::receded);
  const MdResult fpu =
      engine::run_md(c, FpuBond{c.springs.data(), 2.0}, engine::resolved(c, o), nullptr);
  o.dt = default_md_step(c, o) / 2;
  const MdResult fpu_fine =
      engine::run_md(c, FpuBond{c.springs.data(), 2.0}, engine::resolved(c, o), nullptr);
  EXPECT_EQ(fpu.stop_reason, StopReason::receded);
  EXPECT_LT(fpu.energy_drift, 1e-6);
  EXPECT_NEAR(fpu.energy_drift / fpu_fine.energy_drift, 4.0, 0.8);
  EXPECT_GT(std::abs(fpu.eta - harmonic.eta), 1e-6);  // the anharmonicity matters
}

// Yoshida's composition keeps order 4 through located impacts (hard) and crossings (soft).
TEST(Md, Yoshida4IsFourthOrderThroughTheWall) {
  struct Case {
    Chain chain;
    WallKind wall;
    double zeta;
  };
  for (const Case& k : {Case{homogeneous(20, 1.0), WallKind::hard, 0.0},
                        Case{cushioned(15, 0.3), WallKind::hard, 0.0},
                        Case{random_chain(12, 21, 0.4, 0.5), WallKind::hard, 0.0},
                        Case{homogeneous(9, 8.0), WallKind::soft, 10.0},
                        Case{cushioned(15, 0.3), WallKind::soft, 2.0}}) {
    const ExactResult exact = exact_eta(k.chain, k.wall, k.zeta, 1.0);
    MdOptions o;
    o.integrator = Integrator::yoshida4;
    o.wall = k.wall;
    o.zeta = k.zeta;
    // From 100x the paper's step down: at its step the error is already near rounding.
    const double dt0 = 100.0 * default_md_step(k.chain, o);
    const Convergence y4 = convergence(k.chain, o, exact.eta, dt0, 4);
    EXPECT_NEAR(y4.order, 4.0, 0.3) << k.chain.name << " zeta " << k.zeta << ": " << describe(y4);
    EXPECT_LT(y4.errors.back(), 1e-6) << k.chain.name;
    o.dt = dt0 / 8;
    EXPECT_EQ(md(k.chain, o).collisions, exact.collisions) << k.chain.name;
  }
}

namespace {

MdOptions bond_options(BondKind bond, double velocity) {
  MdOptions o;
  o.integrator = Integrator::yoshida4;
  o.bond = bond;
  o.velocity = velocity;
  o.dt = 0.01;  // Yoshida at 10x the paper's step: errors ~1e-11 here
  if (bond == BondKind::fpu_alpha) o.alpha = 0.5;
  if (bond == BondKind::fpu_beta) o.beta = 1.0;
  if (bond == BondKind::toda) o.toda_b = 1.0;
  return o;
}

}  // namespace

// Every bond with a harmonic limit is the harmonic chain of its k at small v_c; fpu-alpha and
// fpu-beta approach it as v and v^2 (the first correction of eta is odd in alpha, even in
// beta: a scaling argument gives exponents 1 and 2, fitted here).
TEST(Md, NonlinearBondsApproachTheHarmonicLimit) {
  const Chain c = homogeneous(20, 1.0);
  const double harmonic = exact_eta(c, WallKind::hard, 0.0, 1.0).eta;
  for (BondKind bond :
       {BondKind::fpu_alpha, BondKind::fpu_beta, BondKind::toda, BondKind::lennard_jones}) {
    std::vector<double> speeds, gaps;
    for (double v = 1e-3; v <= 1.01e-2; v *= std::sqrt(10.0)) {
      const MdResult r = md(c, bond_options(bond, v));
      EXPECT_EQ(r.stop_reason, StopReason::receded) << to_string(bond) << " v " << v;
      EXPECT_LT(r.energy_drift, 1e-9) << to_string(bond);
      speeds.push_back(v);
      gaps.push_back(std::abs(r.eta - harmonic));
    }
    const double exponent = fitted_power(speeds, gaps);
    EXPECT_LT(gaps.front(), 1e-3) << to_string(bond);
    if (bond == BondKind::fpu_beta) {
      EXPECT_NEAR(exponent, 2.0, 0.05) << to_string(bond);
    } else {
      EXPECT_NEAR(exponent, 1.0, 0.1) << to_string(bond);
    }
    RecordProperty(std::string(to_string(bond)) + "_exponent", std::to_string(exponent));
  }
}

// Hertz's equations are scale invariant and so is the default step (md.hpp): eta is the same
// at v_c = 1e-3, 1 and 1e3 to rounding, and differs from the harmonic chain's.
TEST(Md, HertzEtaIsIndependentOfSpeed) {
  const Chain c = homogeneous(20, 1.0);
  MdOptions o = bond_options(BondKind::hertz, 1.0);
  o.dt = 0.0;
  const MdResult base = md(c, o);
  EXPECT_EQ(base.stop_reason, StopReason::receded);
  for (double v : {1e-3, 1e3}) {
    o.velocity = v;
    const MdResult r = md(c, o);
    EXPECT_NEAR(r.eta, base.eta, 1e-11) << v;
    EXPECT_EQ(r.collisions, base.collisions) << v;
    EXPECT_EQ(r.stop_reason, StopReason::receded);
  }
  EXPECT_GT(std::abs(base.eta - exact_eta(c, WallKind::hard, 0.0, 1.0).eta), 1e-3);
}

// How runs end: proved for bounded bonds and for Hertz beads; a Lennard-Jones chain whose bonds
// can break (E_int above the well depth) by the stated criterion; fpu-alpha compressed past its
// barrier collapses (unstable, not final).
TEST(Md, NonlinearRunsEndWithTheirReason) {
  const Chain c = homogeneous(20, 1.0);
  EXPECT_EQ(md(c, bond_options(BondKind::toda, 1.0)).stop_reason, StopReason::receded);
  EXPECT_EQ(md(c, bond_options(BondKind::fpu_beta, 1.0)).stop_reason, StopReason::receded);
  const MdResult lj = md(c, bond_options(BondKind::lennard_jones, 1.0));
  EXPECT_EQ(lj.stop_reason, StopReason::quiet);
  EXPECT_TRUE(is_final(lj.stop_reason));
  EXPECT_EQ(md(c, bond_options(BondKind::fpu_alpha, 1.0)).stop_reason, StopReason::unstable);
}

// The observer is asked every 512 steps through the loop control all engines share
// (impact_loop.hpp); the stop it asks for ends the run there, as interrupted.
TEST(Md, AnObserverStopsTheRunAtItsQuestion) {
  struct StopAfter : Observer {
    int left = 2, asked = 0;
    bool keep_going(const State&) override {
      ++asked;
      return left-- > 0;
    }
  };
  for (const Integrator integrator :
       {Integrator::euler_cromer, Integrator::velocity_verlet, Integrator::yoshida4}) {
    StopAfter observer;
    MdOptions o;
    o.integrator = integrator;
    const MdResult r = md(homogeneous(100), o, &observer);
    EXPECT_EQ(r.stop_reason, StopReason::interrupted);
    EXPECT_EQ(observer.asked, 3);
    EXPECT_EQ(r.steps, 3u * 512u);
  }
}

TEST(Md, BadOptionsNameTheField) {
  const Chain c = homogeneous(5);
  auto field_of = [&](MdOptions o) {
    try {
      md(c, o);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  MdOptions o;
  o.zeta = 1.0;  // hard wall with a zeta
  EXPECT_EQ(field_of(o), "zeta");
  o = {};
  o.wall = WallKind::soft;  // soft without zeta
  EXPECT_EQ(field_of(o), "zeta");
  o = {};
  o.dt = -1.0;
  EXPECT_EQ(field_of(o), "dt");
  o = {};
  o.duration = std::nan("");
  EXPECT_EQ(field_of(o), "duration");
  o = {};
  o.alpha = 1.0;  // a parameter of another bond
  EXPECT_EQ(field_of(o), "alpha");
  o = {};
  o.bond = BondKind::toda;  // neither toda parameter
  EXPECT_EQ(field_of(o), "toda_b");
  o.toda_b = -1.0;
  EXPECT_EQ(field_of(o), "toda_b");
  o = {};
  o.bond = BondKind::fpu_beta;
  o.beta = std::nan("");
  EXPECT_EQ(field_of(o), "beta");
  o = {};
  o.bond = BondKind::hertz;
  o.velocity = 1e20;  // nonlinear bonds are not rescaled
  EXPECT_EQ(field_of(o), "velocity");
}

// The claims of paper Sec. II: the molecular-dynamics check of the normal-mode method.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "reproduce/claims.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/md.hpp"
#include "restitution/recorders.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/stats.hpp"

namespace restitution::reproduction {

namespace {

// MD against the normal modes on the three n = 100 chains: energy drift in both readings of
// the step, and eta.
struct Accuracy {
  json scaled = json::object(), literal = json::object(), eta_pairs = json::object();
  double worst_scaled = 0, worst_literal = 0, worst_eta = 0, nm_energy = 0;
};

Accuracy md_against_modes() {
  // "Using a time step dt = (0.001) sqrt(m/k), ... the energy is constant within 0.05% for
  // various n = 100 chains, both homogeneous and not." For a chain that is not homogeneous, k
  // must be one of its springs: the stiffest keeps dt the same fraction of the fastest period
  // (the scaled reading). Read literally in the paper's units (dt = 0.001) it is reported too.
  Accuracy a;
  for (const Chain& ch : {homogeneous(100), cushioned(100, 0.2), random_chain(100, 1)}) {
    const HardWallResult exact = hard(ch);
    a.nm_energy = std::max(a.nm_energy, exact.energy_error);
    for (int reading = 0; reading < 2; ++reading) {
      MdOptions o;
      o.integrator = Integrator::euler_cromer;
      o.energy_every = 1;
      if (reading == 1) o.dt = 0.001;
      const MdResult r = md(ch, o, run_observer());
      require_final(r.stop_reason, "md, " + ch.name);
      (reading == 0 ? a.scaled : a.literal)[ch.name] = r.energy_drift;
      double& worst = reading == 0 ? a.worst_scaled : a.worst_literal;
      worst = std::max(worst, r.energy_drift);
      if (reading == 0) {
        a.eta_pairs[ch.name] = {{"md", r.eta}, {"normal_modes", exact.eta}};
        a.worst_eta = std::max(a.worst_eta, std::abs(r.eta - exact.eta));
      }
    }
  }
  return a;
}

void accuracy_claims(Context& ctx, const Accuracy& a) {
  ctx.claims.add(
      {.id = "md_energy",
       .section = "II",
       .claim = "Euler-Cromer with dt = 0.001 sqrt(m/k): 'the energy of the system is constant "
                "within an error margin of at most 0.05% for various n = 100 chains'",
       .paper = 5e-4,
       .measured = {{"worst_scaled", a.worst_scaled},
                    {"worst_literal", a.worst_literal},
                    {"scaled", a.scaled},
                    {"literal", a.literal}},
       .check = check::of("worst_scaled", check::at_most(5e-4)),
       .how = "max over the run of |E(t)/E_0 - 1| for homogeneous, cushioned, random n = 100; "
              "judged on the scaled reading dt = 0.001 sqrt(m / k_max), the one the paper's "
              "'sqrt(m/k)' names for a chain with several k",
       .command = "build/restitution md --n 100 --integrator euler-cromer --json  (energy_drift)",
       .note = fmt::format("read literally (dt = 0.001 in a/v_c whatever the springs) the worst "
                           "drift is {:.2g}, {} the 0.05%",
                           a.worst_literal, a.worst_literal <= 5e-4 ? "within" : "beyond")});

  ctx.claims.add(
      {.id = "md_comparable",
       .section = "II",
       .claim = "molecular and normal mode dynamics 'lead to comparable results'",
       .paper = "comparable",
       .measured = {{"largest_eta_difference", a.worst_eta}, {"eta", a.eta_pairs}},
       .check = check::of("largest_eta_difference", check::at_most(0.01)),
       .how = "|eta_MD - eta_modes| for the same three n = 100 chains, Euler-Cromer at dt = "
              "0.001 sqrt(m / k_max); 'comparable' read as within 0.01",
       .command = "build/restitution md --n 100 --integrator euler-cromer --json; "
                  "build/restitution hard --n 100 --json"});
  ctx.claims.add(
      {.id = "md_less_accurate",
       .section = "II",
       .claim = "normal mode dynamics is 'more accurate': 'every calculation ... can essentially "
                "be reduced to machine accuracy'",
       .paper = "more accurate",
       .measured = {{"md_energy_drift", a.worst_scaled},
                    {"modes_energy_error", a.nm_energy},
                    {"ratio", a.worst_scaled / std::max(a.nm_energy, 1e-300)}},
       .check = check::all({check::of("ratio", check::at_least(100.0)),
                            check::of("modes_energy_error", check::at_most(1e-12))}),
       .how = "energy conservation of each method on the three n = 100 chains: MD's largest "
              "|E(t)/E_0 - 1| against the normal modes' |E_end/E_0 - 1|; more accurate read as "
              "100 times smaller and at machine accuracy (<= 1e-12)",
       .command = "build/restitution md --n 100 --json; build/restitution hard --n 100 --json"});
}

// The best of `repeat` wall-clock times of f (s).
template <class F>
double best_seconds(F&& f, int repeat) {
  using clock = std::chrono::steady_clock;
  double best = 1e300;
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(clock::now() - t0).count());
  }
  return best;
}

// Both methods over the same sizes in both modes. The judged measure is a count of work, so
// that the verdict cannot depend on the machine or its load: MD's particle-steps (steps x n)
// and the normal modes' mode-passes (passes over all modes x n). Wall-clock times, best of
// repeats, are reported beside them and never judged.
struct Cost {
  json ratio_by_n = json::object();  // wall-clock MD / normal modes, n = 50..400
  double md_work_100 = 0, nm_work_100 = 0;
  double p_md = 0, p_nm = 0, time_md = 0, time_nm = 0;  // fitted exponents of work and time
};

Cost md_and_modes_cost(bool quick) {
  Cost cost;
  MdOptions o;
  o.integrator = Integrator::euler_cromer;
  const int md_repeat = quick ? 1 : 3, nm_repeat = quick ? 5 : 50;
  std::vector<double> sizes, work_md, t_md, t_nm;
  for (std::size_t n : {50u, 100u, 200u, 400u}) {
    const Chain h = homogeneous(n);
    MdResult r_md;
    HardWallResult r_nm;
    const double a = best_seconds([&] { r_md = md(h, o); }, md_repeat);
    const double b = best_seconds([&] { r_nm = hard(h); }, nm_repeat);
    const double nn = static_cast<double>(n);
    sizes.push_back(nn);
    work_md.push_back(static_cast<double>(r_md.steps) * nn);
    t_md.push_back(a);
    t_nm.push_back(b);
    cost.ratio_by_n[fmt::format("n={}", n)] = a / b;
    if (n == 100)
      cost.md_work_100 = work_md.back(), cost.nm_work_100 = static_cast<double>(r_nm.passes) * nn;
  }
  // The normal-mode method's O(n^2) is counted where its fixed costs do not hide it in time.
  std::vector<double> sizes_nm, work_nm, t_nm_large;
  for (std::size_t n : {1000u, 2000u, 4000u, 8000u}) {
    const Chain h = homogeneous(n);
    sizes_nm.push_back(static_cast<double>(n));
    HardWallOptions modes;  // the paper's normal-mode method (the convolution engine is not)
    modes.engine = HardWallEngine::modes;
    HardWallResult r;
    t_nm_large.push_back(best_seconds([&] { r = hard(h, {}, modes); }, quick ? 1 : 3));
    work_nm.push_back(static_cast<double>(r.passes) * static_cast<double>(n));
  }
  cost.p_md = -fit_power_law(sizes, work_md).beta;
  cost.p_nm = -fit_power_law(sizes_nm, work_nm).beta;
  cost.time_md = -fit_power_law(sizes, t_md).beta;
  cost.time_nm = -fit_power_law(sizes_nm, t_nm_large).beta;
  return cost;
}

void cost_claims(Context& ctx, const Cost& cost) {
  const double at100 = cost.ratio_by_n["n=100"].get<double>();
  ctx.claims.add(
      {.id = "md_speed",
       .section = "II",
       .claim = "normal-mode dynamics 'is faster by a factor of about 20' than Euler-Cromer MD",
       .paper = 20.0,
       .measured = {{"time_ratio_n100", at100},
                    {"work_ratio_n100", cost.md_work_100 / cost.nm_work_100},
                    {"md_particle_steps_n100", cost.md_work_100},
                    {"normal_modes_mode_passes_n100", cost.nm_work_100}},
       .check = nullptr,
       .how = "not checkable: a speed ratio belongs to two implementations and a machine, and "
              "on a busy machine the measured ratio moves by a factor 2-4 between runs. Shown: "
              "the best-of-repeats time ratio at n = 100 on this machine, and the ratio of "
              "counted work (MD particle-steps against normal-mode passes x modes)",
       .command = "make bench  (Peers table)",
       .note = fmt::format("time ratio by n (this run, this machine): {}; MD's eta error at "
                           "n = 100 is in md_comparable. Both costs are O(n^2) (md_order)",
                           cost.ratio_by_n.dump())});
  ctx.claims.add(
      {.id = "md_order",
       .section = "II",
       .claim = "'both molecular and normal mode dynamics involve an order n^2 operation to find "
                "eta'",
       .paper = 2.0,
       .measured = {{"md", cost.p_md}, {"normal_modes", cost.p_nm}},
       .check = check::each(check::within(2.0, 0.2)),
       .how = "fitted exponent of the counted work against n: MD's particle-steps over n = "
              "50..400, the normal modes' mode-passes (passes over all modes x n, --engine "
              "modes) over n = 1000..8000; the counts do not depend on the machine",
       .command = "build/restitution md --n N --integrator euler-cromer --json (steps); "
                  "build/restitution hard --n N --engine modes --json (passes)",
       .note = fmt::format("wall-clock exponents of the same runs (reported, not judged): MD "
                           "{:.2f}, normal modes {:.2f}",
                           cost.time_md, cost.time_nm)});
}

}  // namespace

// MD's accuracy against the normal modes, then the two methods' costs (the claims table keeps
// this order).
void section2_md(Context& ctx) {
  accuracy_claims(ctx, md_against_modes());
  cost_claims(ctx, md_and_modes_cost(ctx.settings.quick));
}

}  // namespace restitution::reproduction

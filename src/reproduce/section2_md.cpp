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

void section2_md(Context& ctx) {
  const bool quick = ctx.settings.quick;
  // "Using a time step dt = (0.001) sqrt(m/k), ... the energy is constant within 0.05% for
  // various n = 100 chains, both homogeneous and not." For a chain that is not homogeneous, k
  // must be one of its springs: the stiffest keeps dt the same fraction of the fastest period
  // (the scaled reading). Read literally in the paper's units (dt = 0.001) it is reported too.
  json scaled = json::object(), literal = json::object();
  double worst_scaled = 0, worst_literal = 0;
  for (const Chain& ch : {homogeneous(100), cushioned(100, 0.2), random_chain(100, 1)}) {
    for (int reading = 0; reading < 2; ++reading) {
      MdOptions o;
      o.integrator = Integrator::euler_cromer;
      o.energy_every = 1;
      if (reading == 1) o.dt = 0.001;
      const MdResult r = md(ch, o, run_observer());
      require_final(r.stop_reason, "md, " + ch.name);
      (reading == 0 ? scaled : literal)[ch.name] = r.energy_drift;
      double& worst = reading == 0 ? worst_scaled : worst_literal;
      worst = std::max(worst, r.energy_drift);
    }
  }
  ctx.claims.add(
      {.id = "md_energy",
       .section = "II",
       .claim = "Euler-Cromer with dt = 0.001 sqrt(m/k): 'the energy of the system is constant "
                "within an error margin of at most 0.05% for various n = 100 chains'",
       .paper = 5e-4,
       .measured = {{"worst_scaled", worst_scaled},
                    {"worst_literal", worst_literal},
                    {"scaled", scaled},
                    {"literal", literal}},
       .check = check::of("worst_scaled", check::at_most(5e-4)),
       .how = "max over the run of |E(t)/E_0 - 1| for homogeneous, cushioned, random n = 100; "
              "judged on the scaled reading dt = 0.001 sqrt(m / k_max), the one the paper's "
              "'sqrt(m/k)' names for a chain with several k",
       .command = "build/restitution md --n 100 --integrator euler-cromer --json  (energy_drift)",
       .note = fmt::format("read literally (dt = 0.001 in a/v_c whatever the springs) the worst "
                           "drift is {:.2g}, {} the 0.05%",
                           worst_literal, worst_literal <= 5e-4 ? "within" : "beyond")});

  using clock = std::chrono::steady_clock;
  auto seconds = [](auto&& f, int repeat) {
    double best = 1e300;
    for (int i = 0; i < repeat; ++i) {
      const auto t0 = clock::now();
      f();
      best = std::min(best, std::chrono::duration<double>(clock::now() - t0).count());
    }
    return best;
  };
  MdOptions o;
  o.integrator = Integrator::euler_cromer;
  // Both methods over the same sizes, best of repeats: the cost's order in n and the ratio.
  std::vector<double> sizes, t_md, t_nm;
  json ratio_by_n = json::object();
  double eta_error = 0;
  for (std::size_t n : quick ? std::vector<std::size_t>{50, 100, 200}
                             : std::vector<std::size_t>{50, 100, 200, 400}) {
    const Chain h = homogeneous(n);
    double eta_md = 0, eta_nm = 0;
    const double a = seconds([&] { eta_md = md(h, o).eta; }, 3);
    const double b = seconds([&] { eta_nm = hard(h).eta; }, 50);
    sizes.push_back(static_cast<double>(n));
    t_md.push_back(a);
    t_nm.push_back(b);
    ratio_by_n[fmt::format("n={}", n)] = a / b;
    if (n == 100) eta_error = std::abs(eta_md - eta_nm);
  }
  // The normal-mode method's O(n^2) shows only where its run time is not fixed costs.
  std::vector<double> sizes_nm, t_nm_large;
  for (std::size_t n : quick ? std::vector<std::size_t>{1000, 2000, 4000}
                             : std::vector<std::size_t>{1000, 2000, 4000, 8000}) {
    const Chain h = homogeneous(n);
    sizes_nm.push_back(static_cast<double>(n));
    HardWallOptions modes;  // the paper's normal-mode method (the convolution engine is not)
    modes.engine = HardWallEngine::modes;
    t_nm_large.push_back(seconds([&] { hard(h, {}, modes); }, 3));
  }
  const double at100 = ratio_by_n["n=100"].get<double>();
  const double p_md = -fit_power_law(sizes, t_md).beta;
  const double p_nm = -fit_power_law(sizes_nm, t_nm_large).beta;
  ctx.claims.add(
      {.id = "md_speed",
       .section = "II",
       .claim = "normal-mode dynamics 'is faster by a factor of about 20 and more accurate' than "
                "Euler-Cromer MD",
       .paper = 20.0,
       .measured = at100,
       .check = check::all({check::at_least(10.0), check::at_most(40.0)}),
       .how = "best-of-repeats time ratio, homogeneous n = 100 (the paper's n), one run of this "
              "machine; 'about 20' read as within a factor 2",
       .command = "make bench  (Peers table)",
       .note =
           fmt::format("the ratio by n: {}; MD's eta error at n = 100: {:.1e}. A speed ratio "
                       "belongs to two implementations and a machine. Both costs are O(n^2) "
                       "(md_order: exponents {:.2f} and {:.2f}), so at large n the ratio "
                       "goes as n^({:+.2f}), not as n; at these small n the normal modes' fixed "
                       "costs still weigh",
                       ratio_by_n.dump(), eta_error, p_md, p_nm, p_md - p_nm)});
  ctx.claims.add(
      {.id = "md_order",
       .section = "II",
       .claim = "'both molecular and normal mode dynamics involve an order n^2 operation to find "
                "eta'",
       .paper = 2.0,
       .measured = {{"md", p_md}, {"normal_modes", p_nm}},
       .check = check::each(check::within(2.0, 0.2)),
       .how = fmt::format("fitted exponent of the run time against n: MD over n = 50..{}, normal "
                          "modes over n = 1000..{} (below, fixed costs hide it)",
                          sizes.back(), sizes_nm.back()),
       .command = "build/restitution md --n N --integrator euler-cromer; build/restitution hard "
                  "--n N --engine modes"});
}

}  // namespace restitution::reproduction

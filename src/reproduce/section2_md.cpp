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
  double worst = 0;
  json drifts = json::object();
  for (const Chain& ch : {homogeneous(100), cushioned(100, 0.2), random_chain(100, 1)}) {
    MdOptions o;
    o.integrator = Integrator::euler_cromer;
    o.energy_every = 1;
    const MdResult r = md(ch, o, run_observer());
    require_final(r.stop_reason, "md, " + ch.name);
    drifts[ch.name] = r.energy_drift;
    worst = std::max(worst, r.energy_drift);
  }
  ctx.claims.add("md_energy", "II",
                 "Euler-Cromer, dt = 0.001 sqrt(m/k): energy constant within 0.05% for n = 100 "
                 "chains",
                 5e-4, drifts, verdict(worst <= 5e-4),
                 "max over the run of |E(t)/E_0 - 1| for homogeneous, cushioned, random n = 100; "
                 "agrees at or below 5e-4",
                 "build/restitution md --n 100 --integrator euler-cromer --json  (energy_drift)",
                 "dt uses the stiffest spring, 0.001 sqrt(m / k_max)");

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
  const Chain h = homogeneous(100);
  MdOptions o;
  o.integrator = Integrator::euler_cromer;
  double eta_md = 0, eta_nm = 0;
  const double t_md = seconds([&] { eta_md = md(h, o).eta; }, 3);
  const double t_nm = seconds([&] { eta_nm = hard(h).eta; }, 20);
  const double speedup = t_md / t_nm;
  ctx.claims.add(
      "md_speed", "II",
      "normal modes are about 20x faster than Euler-Cromer MD (and more accurate)", 20.0, speedup,
      verdict(speedup >= 10 && speedup <= 40),
      "best-of-repeats time ratio, homogeneous n = 100, one thread of this machine; "
      "agrees within a factor 2 of 20",
      "make bench  (Peers table)",
      fmt::format("MD {:.4f} s, eta error {:.1e}; normal modes {:.5f} s. The ratio grows "
                  "~n (MD steps ~ T / dt ~ n): ~300x at n = 1000 (make bench)",
                  t_md, std::abs(eta_md - eta_nm), t_nm));
}

}  // namespace restitution::reproduction

#pragma once
// MD's wall evaluators, beside the bond evaluators of bonds.hpp: the integration
// (md_integration.hpp) is templated on both, so a wall is one type here and one line in
// with_wall(), not branches through the integrators.
//
// A wall acts on particle 1 only, at u_1 = x_1 = 0. Each evaluator has
//   kind               its WallKind (vocabulary.hpp)
//   stiff              whether it takes the stiffness zeta (then a member `zeta`, which counts in
//                      the default step, the caps, the stability limit and the unit scaling, as a
//                      spring of K' would); a wall that is not stiff needs zeta = 0
//   force(x1, branch)  the force on particle 1. branch -1: the law that holds at x1; 1 the inside
//                      law (x_1 < 0), 0 the outside one, which a step that must stay smooth uses
//                      throughout (Yoshida's composition leaves [t, t + h], md_integration.hpp)
//   energy(x1)         its potential energy
//   penetrable         whether x_1 < 0 is allowed. If not, x_1 = 0 reflects v_1: contacts are
//                      impacts, recorded at the reflection; otherwise contacts are the phases with
//                      particle 1 inside (x_1 < 0), recorded by their start
//   kinked             whether the force law changes at x_1 = 0: under ImpactRule::located a step
//                      is cut where the integrator's own x_1 crosses 0, which keeps its order
//   lets_go            whether there is no force for x_1 > 0: the chain is then free off the wall
//                      and the state can prove that contact is over (md_end.hpp); a wall that
//                      holds on (the well) has no end of its own and runs for exactly
//                      `duration`, default_duration(chain) unless given
#include <cmath>
#include <stdexcept>

#include "restitution/chain.hpp"
#include "restitution/md.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution::engine {

struct HardWall {  // x_1 = 0 reflects
  static constexpr WallKind kind = WallKind::hard;
  static constexpr bool stiff = false, penetrable = false, kinked = true, lets_go = true;
  double force(double, int) const { return 0.0; }
  double energy(double) const { return 0.0; }
};

struct SoftWall {  // one-sided: force -zeta x_1 while x_1 < 0
  static constexpr WallKind kind = WallKind::soft;
  static constexpr bool stiff = true, penetrable = true, kinked = true, lets_go = true;
  double zeta;
  double force(double x1, int branch) const {
    if (branch < 0 ? x1 < 0.0 : branch == 1) return -zeta * x1;
    return 0.0;
  }
  double energy(double x1) const {
    if (x1 < 0.0) return 0.5 * zeta * x1 * x1;
    return 0.0;
  }
};

struct HarmonicWell {  // zeta x_1^2 / 2 on both sides (paper Sec. V)
  static constexpr WallKind kind = WallKind::well;
  static constexpr bool stiff = true, penetrable = true, kinked = false, lets_go = false;
  double zeta;
  double force(double x1, int) const { return -zeta * x1; }
  double energy(double x1) const { return 0.5 * zeta * x1 * x1; }
  // Half a period of the lowest mode of K' (paper Sec. V).
  double default_duration(const Chain& chain) const {
    const Spectrum s = wall_spectrum(chain, zeta);
    return std::acos(-1.0) / s.omega[0];
  }
};

// x, rounded to a double that the compiler cannot fuse into the sum it enters. GCC's default
// -ffp-contract=fast turns zeta * x1 + tension into one FMA where a wall's force is a plain
// product (the well) but not where it is chosen by a branch (the soft wall): read through this,
// a wall's force is the same number whichever way its evaluator is written.
inline double rounded(double x) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  asm("" : "+x"(x));
#elif defined(__GNUC__) && defined(__aarch64__)
  asm("" : "+w"(x));
#else
  volatile double held = x;
  x = held;
#endif
  return x;
}

// f(wall) with the evaluator of options.wall: MD's one switch over WallKind.
template <class F>
decltype(auto) with_wall(const MdOptions& options, F&& f) {
  switch (options.wall) {
    case WallKind::hard:
      return f(HardWall{});
    case WallKind::soft:
      return f(SoftWall{options.zeta});
    case WallKind::well:
      return f(HarmonicWell{options.zeta});
  }
  throw std::logic_error("with_wall: a WallKind without its evaluator");
}

}  // namespace restitution::engine

#include "restitution/exact.hpp"

#include "restitution/hard_wall.hpp"
#include "restitution/soft_wall.hpp"

namespace restitution {

ExactResult exact_eta(const Chain& chain, WallKind wall, double zeta, double velocity,
                      SpectrumSolver solver) {
  const Spectrum free = spectrum(chain, solver);
  ExactResult out;
  switch (wall) {
    case WallKind::hard: {
      HardWallOptions o;
      o.velocity = velocity;
      const HardWallResult r = run_hard_wall(chain, free, o);
      out = {r.eta, r.collisions, "hard wall, normal-mode mapping"};
      break;
    }
    case WallKind::soft: {
      SoftWallOptions o;
      o.zeta = zeta;
      o.velocity = velocity;
      const SoftWallResult r = run_soft_wall(chain, free, o);
      out = {r.eta, r.contacts, "one-sided soft wall, piecewise normal modes"};
      break;
    }
    case WallKind::well: {
      const WellResult r = run_harmonic_well(chain, free, zeta);
      out = {r.eta, 0, "harmonic well, exact modes of K', half period of the lowest mode"};
      break;
    }
  }
  return out;
}

}  // namespace restitution

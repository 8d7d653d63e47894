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
      const HardWallResult r = hard_wall(chain, free, o);
      out = {r.eta, r.collisions, r.stop_reason, "hard wall, normal-mode mapping"};
      break;
    }
    case WallKind::soft: {
      SoftWallOptions o;
      o.zeta = zeta;
      o.velocity = velocity;
      const SoftWallResult r = soft_wall(chain, free, o);
      out = {r.eta, r.collisions, r.stop_reason, "one-sided soft wall, piecewise normal modes"};
      break;
    }
    case WallKind::well: {
      const WellResult r = harmonic_well(chain, free, zeta);
      out = {r.eta, 0, r.stop_reason,
             "harmonic well, exact modes of K', half period of the lowest mode"};
      break;
    }
  }
  return out;
}

}  // namespace restitution

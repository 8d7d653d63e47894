// Using restitution as a C++ library: eta of the homogeneous chain for a few sizes, and the
// per-impact story of one run. Built as build/examples/eta_vs_n and run by the tests.
#include <cstdio>

#include "restitution/hard_wall.hpp"
#include "restitution/recorders.hpp"

int main() {
  using namespace restitution;
  std::printf("%6s %20s %6s %12s\n", "n", "eta", "f", "T [t0]");
  for (std::size_t n : {2, 3, 5, 9, 17, 33, 65}) {
    const Chain chain = homogeneous(n, 1.0);
    const HardWallResult r = hard_wall(chain, spectrum(chain));
    std::printf("%6zu %20.15f %6zu %12.6f\n", n, r.eta, r.collisions, r.contact_time);
  }
  // Mode energies E_j^(p) of the paper's n = 9, k = 8 chain (Fig. 4): c.m. and lowest mode.
  const Chain chain = homogeneous(9, 8.0);
  ModeEnergyRecorder energies({0, 1});
  hard_wall(chain, spectrum(chain), {}, &energies);
  for (std::size_t p = 0; p < energies.energies().size(); ++p) {
    std::printf("p = %zu  E_1 = %.6f  E_2 = %.6f\n", p, energies.energies()[p][0],
                energies.energies()[p][1]);
  }
  return 0;
}

// eta of the paper's n = 9, k = 8 chain through an installed restitution package.
#include <cstdio>

#include "restitution/hard_wall.hpp"
#include "restitution/version.hpp"

int main() {
  const restitution::Chain chain = restitution::homogeneous(9, 8.0);
  const auto result = restitution::run_hard_wall(chain, restitution::spectrum(chain));
  std::printf("restitution %s: eta = %.15f, f = %zu\n", restitution::version, result.eta,
              result.collisions);
  return result.collisions == 8 ? 0 : 1;
}

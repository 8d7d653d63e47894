// eta of the paper's n = 9, k = 8 chain through an installed restitution package, and a check
// that the installed headers are the public face only (no engine room).
#include <cstdio>

#include "restitution/hard_wall.hpp"
#include "restitution/version.hpp"

#if __has_include("engine/modal_state.hpp") || __has_include("restitution/modal_state.hpp")
#define ENGINE_VISIBLE 1
#else
#define ENGINE_VISIBLE 0
#endif

int main() {
  const restitution::Chain chain = restitution::homogeneous(9, 8.0);
  const auto result = restitution::hard_wall(chain, restitution::spectrum(chain));
  std::printf("restitution %s (isa: %s): eta = %.17g, f = %zu, installed headers: %s\n",
              restitution::version, restitution::instruction_set(), result.eta, result.collisions,
              ENGINE_VISIBLE ? "ENGINE VISIBLE" : "no engine");
  return result.collisions == 8 && !ENGINE_VISIBLE ? 0 : 1;
}

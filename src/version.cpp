#include "restitution/version.hpp"

namespace restitution {

const char* instruction_set() noexcept {
  return "x86-64"
#if defined(__AVX512F__)
         " avx512f"
#endif
#if defined(__AVX2__)
         " avx2"
#endif
#if defined(__FMA__)
         " fma"
#endif
      ;
}

}  // namespace restitution

#pragma once
// The exact (normal-mode) answer for any wall kind, for cross-checks such as `md --compare`:
// hard (hard_wall.hpp), soft one-sided and harmonic well (soft_wall.hpp).
#include <string>

#include "restitution/chain.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution {

struct ExactResult {
  double eta = 0;
  std::size_t collisions = 0;  // hard: impacts; soft: contact phases; well: 0 (no contacts counted)
  StopReason stop_reason = StopReason::receded;  // not final unless is_final(stop_reason)
  std::string model;                             // what was solved, e.g. "hard wall, normal modes"
};

ExactResult exact_eta(const Chain& chain, WallKind wall, double zeta, double velocity,
                      SpectrumSolver solver = SpectrumSolver::automatic);

}  // namespace restitution

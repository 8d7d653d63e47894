// The table of solvers: the one list every front end reads (points.hpp).
#include "solvers.hpp"

#include "restitution/points.hpp"

namespace restitution {

std::span<const Solver> solvers() {
  static const std::vector<Solver> table{run::hard_solver(), run::md_solver(), run::soft_solver(),
                                         run::collide_solver(), run::spectrum_solver()};
  return table;
}

}  // namespace restitution

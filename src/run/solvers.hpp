#pragma once
// Each solver's table entry, defined beside its runner (src/run/<solver>.cpp).
#include "restitution/points.hpp"

namespace restitution::run {

Solver hard_solver();
Solver md_solver();
Solver soft_solver();
Solver collide_solver();
Solver spectrum_solver();  // (not a sweep solver: its result is arrays)

}  // namespace restitution::run

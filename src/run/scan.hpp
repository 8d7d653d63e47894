#pragma once
// FROM:TO:COUNT, log-spaced: the scans of `soft --zeta-scan` and `md --velocity-scan`, and the
// loop both run over the scan's values.
#include <cstddef>
#include <functional>
#include <string>

#include "restitution/points.hpp"

namespace restitution::run {

struct Scan {
  double from = 0, to = 0;
  std::size_t count = 0;
  double value(std::size_t i) const;  // from (to / from)^(i / (count - 1))
};

// InputError naming `field` unless 0 < FROM <= TO and 1 <= COUNT <= 100000.
Scan parse_scan(const std::string& text, const char* field);

// The scan's values in order: `solve(i, value)`, then `write(i)` (its row), then ctx's
// scan_progress under `name` ("zeta scan"), counting `unit`s ("zeta 3 of 41"). ctx's
// should_stop, asked before each value and again after its solve, stops the loop: a value
// solved when the stop came gets no row (a stopped run's solve is no result). False when it
// stopped, true when every value has its row.
bool scan_values(const Scan& scan, const RunContext& ctx, const std::string& name,
                 const std::string& unit, const std::function<void(std::size_t, double)>& solve,
                 const std::function<void(std::size_t)>& write);

}  // namespace restitution::run

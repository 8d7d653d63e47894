#pragma once
// FROM:TO:COUNT, log-spaced: the scans of `soft --zeta-scan` and `md --velocity-scan`.
#include <cstddef>
#include <string>

namespace restitution::cli {

struct Scan {
  double from = 0, to = 0;
  std::size_t count = 0;
  double value(std::size_t i) const;  // from (to / from)^(i / (count - 1))
};

// InputError naming `flag` unless 0 < FROM <= TO and 1 <= COUNT <= 100000.
Scan parse_scan(const std::string& text, const char* flag);

}  // namespace restitution::cli

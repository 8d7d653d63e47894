#include "scan.hpp"

#include <cmath>
#include <sstream>

#include "restitution/errors.hpp"

namespace restitution::cli {

double Scan::value(std::size_t i) const {
  if (count == 1) return from;
  return from * std::pow(to / from, static_cast<double>(i) / static_cast<double>(count - 1));
}

Scan parse_scan(const std::string& text, const char* flag) {
  Scan s;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  long long count = 0;
  if (!(in >> s.from >> c1 >> s.to >> c2 >> count) || c1 != ':' || c2 != ':' || !in.eof() ||
      !(std::isfinite(s.from) && std::isfinite(s.to) && s.from > 0 && s.to >= s.from) ||
      count < 1 || count > 100000) {
    throw InputError(flag,
                     "expected FROM:TO:COUNT with 0 < FROM <= TO and 1 <= COUNT <= 100000 "
                     "(log-spaced), got '" +
                         text + "'");
  }
  s.count = static_cast<std::size_t>(count);
  return s;
}

}  // namespace restitution::cli

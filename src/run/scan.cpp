#include "scan.hpp"

#include <cmath>
#include <sstream>

#include "restitution/errors.hpp"

namespace restitution::run {

double Scan::value(std::size_t i) const {
  if (count == 1) return from;
  return from * std::pow(to / from, static_cast<double>(i) / static_cast<double>(count - 1));
}

Scan parse_scan(const std::string& text, const char* field) {
  Scan s;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  long long count = 0;
  if (!(in >> s.from >> c1 >> s.to >> c2 >> count) || c1 != ':' || c2 != ':' || !in.eof() ||
      !(std::isfinite(s.from) && std::isfinite(s.to) && s.from > 0 && s.to >= s.from) ||
      count < 1 || count > 100000) {
    throw InputError(field,
                     "expected FROM:TO:COUNT with 0 < FROM <= TO and 1 <= COUNT <= 100000 "
                     "(log-spaced), got '" +
                         text + "'");
  }
  s.count = static_cast<std::size_t>(count);
  return s;
}

bool scan_values(const Scan& scan, const RunContext& ctx, const std::string& name,
                 const std::string& unit, const std::function<void(std::size_t, double)>& solve,
                 const std::function<void(std::size_t)>& write) {
  const auto stop = [&] { return ctx.should_stop && ctx.should_stop(); };
  for (std::size_t i = 0; i < scan.count; ++i) {
    if (stop()) return false;
    solve(i, scan.value(i));
    if (stop()) return false;
    write(i);
    if (ctx.scan_progress)
      ctx.scan_progress(name, static_cast<double>(i + 1) / static_cast<double>(scan.count),
                        unit + " " + std::to_string(i + 1) + " of " + std::to_string(scan.count));
  }
  return true;
}

}  // namespace restitution::run

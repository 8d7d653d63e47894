#include "restitution/errors.hpp"

#include <charconv>
#include <cmath>

namespace restitution {

std::string format_number(double x) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
  return std::string(buffer, end);
}

void require_positive(double x, const std::string& field) {
  if (!std::isfinite(x) || x <= 0.0) {
    throw InputError(field, "must be positive and finite, got " + format_number(x));
  }
}

}  // namespace restitution

#pragma once
// Errors the library reports to its callers.
//
// InputError: the caller's input (a flag, a chain file, an option) is unusable. It names the
// field, so that the CLI can print one line "error: <field>: <message>" and exit with code 2,
// and the Python module can raise ValueError with the same text.
#include <stdexcept>
#include <string>

namespace restitution {

class InputError : public std::invalid_argument {
 public:
  InputError(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const noexcept { return field_; }  // e.g. "--n", "springs[3]"
  // The message without the "<field>: " prefix (to name the field differently, e.g. as a flag).
  std::string message() const { return std::string(what()).substr(field_.size() + 2); }

 private:
  std::string field_;
};

// A long computation stopped on request (a progress callback returned false) before it had a
// result to give: the spectrum solver's loops. (Solvers that have a partial result return it
// with StopReason::interrupted instead.)
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& what) : std::runtime_error(what + ": interrupted") {}
};

// The shortest text that reads back as x ("1e-300", "0.1", "inf").
std::string format_number(double x);

// Throws InputError(field, "must be positive and finite, got x") unless 0 < x < infinity.
void require_positive(double x, const std::string& field);

}  // namespace restitution

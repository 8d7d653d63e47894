#pragma once
// Errors the library reports to its callers.
//
// InputError: the caller's input (a flag, a chain file, an option) is unusable. It names the
// field, so that the CLI can print one line "error: <field>: <message>" and exit with code 2.
#include <stdexcept>
#include <string>

namespace restitution {

class InputError : public std::invalid_argument {
 public:
  InputError(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const noexcept { return field_; }  // e.g. "--n", "springs[3]"

 private:
  std::string field_;
};

}  // namespace restitution

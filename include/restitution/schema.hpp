#pragma once
// One list of fields per result, and one description per option: everything that names, explains
// or prints a field reads it from here.
//
//   Field<R>    name (the C++ member, the JSON key, the Python attribute), unit, one-line doc,
//               whether the CLI's text summary shows it, and the member itself
//   OptionDoc   an option's name (the CLI's long option without dashes; Python's keyword with
//               '_' for '-'), unit and one-line doc
//
// Readers: the JSON writer (io.hpp: to_json), the Python module (attributes, docstrings), the
// CLI (--help, text summaries, `restitution schema`, which prints the key tables of README.md).
// Units as in docs/conventions.md: t0 (time), a (length), m (mass), a/t0, m a/t0 (impulse),
// m a^2/t0^2 (energy), 1/t0 (frequency), m/t0^2 (stiffness); "" for pure numbers and counts.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "restitution/collide.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/md.hpp"
#include "restitution/perturbation.hpp"
#include "restitution/soft_wall.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution {

template <class R>
struct Field {
  const char* name;
  const char* unit;
  const char* doc;
  bool summary;  // shown in the CLI's text summary
  std::variant<double R::*, std::size_t R::*, StopReason R::*, std::vector<double> R::*> member;

  bool is_array() const noexcept { return member.index() == 3; }
};

// The fields of each result, in the order the JSON writer and the summaries use.
template <class R>
std::span<const Field<R>> fields();
template <>
std::span<const Field<HardWallResult>> fields<HardWallResult>();
template <>
std::span<const Field<SoftWallResult>> fields<SoftWallResult>();
template <>
std::span<const Field<WellResult>> fields<WellResult>();
template <>
std::span<const Field<MdResult>> fields<MdResult>();
template <>
std::span<const Field<PerturbativeResult>> fields<PerturbativeResult>();
template <>
std::span<const Field<CollideResult>> fields<CollideResult>();

struct OptionDoc {
  const char* name;
  const char* unit;
  const char* doc;
};
enum class OptionGroup { chain, hard, soft, md, spectrum, collide };
std::span<const OptionDoc> option_docs(OptionGroup group);
// The description of one option of a group: "doc (unit)". Throws std::logic_error for a name
// the group does not document (a programming error, caught by the tests).
std::string option_help(OptionGroup group, std::string_view name);

}  // namespace restitution

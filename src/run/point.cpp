// State points: a solver's options typed by its field list, and their identity.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "chain_fields.hpp"
#include "restitution/errors.hpp"
#include "restitution/points.hpp"
#include "run/canonical.hpp"

namespace restitution {
namespace {

std::string shown(const nlohmann::json& value) {
  std::string text = value.is_string() ? value.get<std::string>() : value.dump();
  return text.size() > 40 ? text.substr(0, 40) + "..." : text;
}

std::string range_text(const PointField& f) {
  const bool open_top = std::isinf(f.hi);
  if (f.lo == 0 && open_top)
    return f.lo_closed ? "a finite number >= 0" : "a positive finite number";
  const auto num = [](double x) {
    char buffer[32];
    auto [p, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
    return std::string(buffer, p);
  };
  return "a number in " + std::string(f.lo_closed ? "[" : "(") + num(f.lo) + ", " +
         (open_top ? std::string("inf") : num(f.hi)) + (f.hi_closed ? "]" : ")");
}

// A number field's value: a JSON number, or its full text (a command line's).
double as_number(const PointField& f, const nlohmann::json& v) {
  double x = 0;
  bool ok = false;
  if (v.is_number()) {
    x = v.get<double>();
    ok = true;
  } else if (v.is_string()) {  // (strtod: a command line's "+8", " 1" and hex floats too)
    const std::string& t = v.get_ref<const std::string&>();
    char* end = nullptr;
    errno = 0;
    x = t.empty() ? 0.0 : std::strtod(t.c_str(), &end);
    ok = !t.empty() && end == t.c_str() + t.size() && errno != ERANGE;
  }
  const bool in = ok && std::isfinite(x) && (f.lo_closed ? x >= f.lo : x > f.lo) &&
                  (f.hi_closed ? x <= f.hi : x < f.hi);
  if (!in) throw InputError(f.name, "must be " + range_text(f) + ", got '" + shown(v) + "'");
  return x;
}

std::uint64_t as_count(const PointField& f, const nlohmann::json& v) {
  std::uint64_t x = 0;
  bool ok = false;
  if (v.is_number_unsigned()) {
    x = v.get<std::uint64_t>();
    ok = true;
  } else if (v.is_number_integer()) {
    ok = v.get<std::int64_t>() >= 0;
    if (ok) x = static_cast<std::uint64_t>(v.get<std::int64_t>());
  } else if (v.is_number_float()) {  // (a JSON spec's 1e3, a TOML 100.0)
    const double d = v.get<double>();
    ok = d >= 0 && d < 1.8e19 && std::floor(d) == d;
    if (ok) x = static_cast<std::uint64_t>(d);
  } else if (v.is_string()) {
    const std::string& t = v.get_ref<const std::string&>();
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
    ok = !t.empty() && t.find_first_not_of("0123456789") == std::string::npos &&
         ec == std::errc() && p == t.data() + t.size();
  }
  const double d = static_cast<double>(x);
  const bool in = ok && d >= f.lo && d <= f.hi;
  if (!in) {
    const std::string hi = f.hi >= 1.8e19 ? std::string("18446744073709551615")
                                          : std::to_string(static_cast<std::uint64_t>(f.hi));
    throw InputError(f.name, "must be a whole number from " +
                                 std::to_string(static_cast<std::uint64_t>(f.lo)) + " to " + hi +
                                 ", got '" + shown(v) + "'");
  }
  return x;
}

std::string one_of(const PointField& f) {
  std::string words;
  for (const std::string& c : f.choices) words += (words.empty() ? "" : ", ") + c;
  return words;
}

std::string as_word(const PointField& f, const nlohmann::json& v) {
  if (!v.is_string())
    throw InputError(f.name, "expected a string, got " + std::string(v.type_name()));
  const std::string& t = v.get_ref<const std::string&>();
  if (!f.choices.empty() && std::find(f.choices.begin(), f.choices.end(), t) == f.choices.end())
    throw InputError(f.name, "'" + shown(v) + "' is not one of " + one_of(f));
  return t;
}

nlohmann::json typed(const PointField& f, const nlohmann::json& v) {
  switch (f.type) {
    case FieldType::number: {
      const double x = as_number(f, v);
      return x;
    }
    case FieldType::count:
      return as_count(f, v);
    case FieldType::text:
      return as_word(f, v);
    case FieldType::flag:
      if (v.is_boolean()) return v;
      throw InputError(f.name, "expected true or false, got " + std::string(v.type_name()) + " " +
                                   v.dump().substr(0, 40));
    case FieldType::list: {
      nlohmann::json words = nlohmann::json::array();
      if (v.is_array()) {
        for (const nlohmann::json& w : v) words.push_back(as_word(f, w));
      } else if (v.is_string()) {  // the CLI's "impacts,modes"
        std::string item;
        for (char c : v.get<std::string>() + ",") {
          if (c != ',') {
            item += c;
          } else if (!item.empty()) {
            words.push_back(as_word(f, item));
            item.clear();
          }
        }
      } else {
        throw InputError(f.name, "expected a list of words, got " + std::string(v.type_name()));
      }
      return words;
    }
  }
  return v;
}

}  // namespace

const nlohmann::json& PointOptions::at(std::string_view name) const {
  const auto it = values_.find(std::string(name));
  if (it == values_.end())
    throw std::logic_error("point option '" + std::string(name) + "' is not a field");
  return *it;
}
double PointOptions::number(std::string_view name) const {
  const nlohmann::json& v = at(name);
  return v.is_null() ? 0.0 : v.get<double>();
}
std::uint64_t PointOptions::count(std::string_view name) const {
  const nlohmann::json& v = at(name);
  return v.is_null() ? 0 : v.get<std::uint64_t>();
}
const std::string& PointOptions::text(std::string_view name) const {
  static const std::string none;
  const nlohmann::json& v = at(name);
  return v.is_null() ? none : v.get_ref<const std::string&>();
}
bool PointOptions::flag(std::string_view name) const {
  const nlohmann::json& v = at(name);
  return !v.is_null() && v.get<bool>();
}
std::vector<std::string> PointOptions::list(std::string_view name) const {
  const nlohmann::json& v = at(name);
  return v.is_null() ? std::vector<std::string>{} : v.get<std::vector<std::string>>();
}
bool PointOptions::has(std::string_view name, std::string_view word) const {
  const std::vector<std::string> words = list(name);
  return std::find(words.begin(), words.end(), word) != words.end();
}
bool PointOptions::is_null(std::string_view name) const {
  return at(name).is_null();
}

const PointField* Solver::field(std::string_view wanted) const {
  for (const PointField& f : fields)
    if (f.name == wanted) return &f;
  return nullptr;
}

std::string Solver::help(const PointField& f) const {
  if (!f.help.empty()) return f.help;
  for (OptionGroup g : {docs, OptionGroup::chain}) {
    for (const OptionDoc& d : option_docs(g))
      if (f.name == d.name) return option_help(g, f.name);
  }
  throw std::logic_error("the field '" + f.name + "' of " + name + " has no description");
}

const Solver& solver(std::string_view name) {
  std::string known;
  for (const Solver& s : solvers()) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw InputError("solver", "'" + std::string(name) + "' is not a solver (" + known + ")");
}

Point::Point(const Solver& solver, const nlohmann::json& given, bool allow_run_fields)
    : solver_(&solver) {
  if (!given.is_object()) throw InputError("options", "expected an object of options");
  nlohmann::json values = nlohmann::json::object();
  std::set<std::string> names;
  for (const auto& [key, value] : given.items()) {
    const PointField* f = solver.field(key);
    if (f == nullptr)
      throw InputError(key, "is not an option of `" + solver.name + "` (restitution " +
                                solver.name + " --help lists them)");
    if (f->role == FieldRole::run && !allow_run_fields)
      throw InputError(key,
                       "is not available in a sweep (each point's result is its stored JSON; "
                       "a sweep runs one thread per solver)");
    if (value.is_null()) continue;  // (as not given)
    values[key] = typed(*f, value);
    // A flag given as false is its default: not given (a check like "is not available with
    // --initial thermal" asks what was asked for).
    if (f->type == FieldType::flag && !values[key].get<bool>()) continue;
    names.insert(key);
  }
  for (const PointField& f : solver.fields)
    if (!values.contains(f.name)) values[f.name] = f.fallback;
  options_ = PointOptions(std::move(values), std::move(names));
  if (solver.check) solver.check(options_);
}

nlohmann::json Point::identity() const {
  nlohmann::json options = nlohmann::json::object();
  for (const PointField& f : solver_->fields) {
    if (f.role != FieldRole::physics) continue;
    const nlohmann::json& v = options_.values().at(f.name);
    // (canonical_json writes 1.0 as 1: a field's double default and a given integer agree.)
    if (f.since_first || run::canonical_json(v) != run::canonical_json(f.fallback))
      options[f.name] = v;
  }
  nlohmann::json state = {{"solver", solver_->name}, {"options", options}};
  // The contents of the chain files the point reads, beside their paths (a point without one
  // has no "chain_files" key).
  nlohmann::json digests = nlohmann::json::object();
  for (const char* key : {"chain", "other-chain"}) {
    if (solver_->field(key) != nullptr && !options_.is_null(key))
      digests[key] = run::chain_file_digest(key, options_.text(key));
  }
  if (!digests.empty()) state["chain_files"] = digests;
  return state;
}

std::string Point::hash() const {
  return run::sha256_hex(run::canonical_json(identity()));
}

}  // namespace restitution

#include "spec.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <limits>
#include <utility>
#include <vector>

#include "restitution/errors.hpp"
#include "restitution/files.hpp"

namespace restitution::sweep {
namespace {

std::string type_name(const nlohmann::json& v) {
  return std::string(v.type_name());
}

// Skips the string starting at t[i] (basic or literal, one or three quotes); returns the index
// after it (t.size() when unterminated: the parser reports that).
std::size_t skip_string(std::string_view t, std::size_t i) {
  const char quote = t[i];
  const bool triple = t.substr(i, 3) == std::string(3, quote);
  i += triple ? 3 : 1;
  while (i < t.size()) {
    if (quote == '"' && t[i] == '\\') {
      i += 2;
    } else if (triple ? t.substr(i, 3) == std::string(3, quote) : t[i] == quote) {
      return i + (triple ? 3 : 1);
    } else if (!triple && t[i] == '\n') {
      return i;
    } else {
      ++i;
    }
  }
  return t.size();
}

// The deepest nesting of tables and arrays a TOML text asks for, from its syntax alone (an
// upper bound). toml++ bounds inline nesting (TOML_MAX_NESTED_VALUES, 256) but not dotted keys:
// a header "[a.a.a...]" of 10^5 parts is 10^5 nested tables, and toml::parse recurses once per
// level and overflows the stack. So the text is measured before it is parsed.
int toml_depth(std::string_view t) {
  struct Open {
    bool table;
    int depth;
  };
  std::vector<Open> open;  // inline tables and arrays, innermost last
  int base = 0;            // the depth of the table the last header opened (0: the root)
  int holder = 0;          // the depth of the container that holds the next value
  int deepest = 0;
  bool want_key = true;
  // A key up to '=' (or a header's up to ']'): the number of its dotted parts.
  const auto key_parts = [&](std::size_t& i, char end) {
    int parts = 1;
    while (i < t.size() && t[i] != end && t[i] != '\n') {
      if (t[i] == '"' || t[i] == '\'') {
        i = skip_string(t, i);
      } else {
        parts += t[i] == '.' ? 1 : 0;
        ++i;
      }
    }
    return parts;
  };
  for (std::size_t i = 0; i < t.size();) {
    const char c = t[i];
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else if (c == '#') {
      while (i < t.size() && t[i] != '\n') ++i;
    } else if (c == '\n') {
      want_key = want_key || open.empty();
      ++i;
    } else if (want_key && open.empty() && c == '[') {
      const bool array_table = t.substr(i, 2) == "[[";
      i += array_table ? 2 : 1;
      base = key_parts(i, ']') + (array_table ? 1 : 0);
      deepest = std::max(deepest, base);
      while (i < t.size() && t[i] == ']') ++i;
    } else if (want_key && c != '}') {
      const int here = open.empty() ? base : open.back().depth;
      holder = here + key_parts(i, '=') - 1;
      deepest = std::max(deepest, holder + 1);
      want_key = false;
      if (i < t.size() && t[i] == '=') ++i;
    } else if (c == '"' || c == '\'') {
      i = skip_string(t, i);
    } else if (c == '{' || c == '[') {
      open.push_back({c == '{', holder + 1});
      deepest = std::max(deepest, holder + 1);
      holder = holder + 1;
      want_key = c == '{';
      ++i;
    } else if (c == '}' || c == ']') {
      if (!open.empty()) open.pop_back();
      holder = open.empty() ? base : open.back().depth;
      want_key = false;
      ++i;
    } else if (c == ',') {
      if (!open.empty()) {
        holder = open.back().depth;
        want_key = open.back().table;
      }
      ++i;
    } else {
      ++i;
    }
  }
  return deepest;
}

// (Recursion bounded by toml_depth: at most json_depth_limit levels.)
nlohmann::json from_toml(const toml::node& node, const std::string& where) {
  switch (node.type()) {
    case toml::node_type::table: {
      nlohmann::json out = nlohmann::json::object();
      for (auto&& [key, value] : *node.as_table()) {
        const std::string name(key.str());
        out[name] = from_toml(value, files::printable(where.empty() ? name : where + "." + name));
      }
      return out;
    }
    case toml::node_type::array: {
      nlohmann::json out = nlohmann::json::array();
      for (const toml::node& item : *node.as_array()) out.push_back(from_toml(item, where));
      return out;
    }
    case toml::node_type::string:
      return node.as_string()->get();
    case toml::node_type::integer:
      return node.as_integer()->get();
    case toml::node_type::floating_point:
      return node.as_floating_point()->get();
    case toml::node_type::boolean:
      return node.as_boolean()->get();
    default:
      throw InputError(where, "dates and times are not option values");
  }
}

// "A:B" with A, B integers: the inclusive range (nullopt: not a range; a string option's value).
bool parse_range(const std::string& text, long long& from, long long& to) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) return false;
  const char* begin = text.data();
  const char* middle = begin + colon;
  const char* end = begin + text.size();
  auto [p, e1] = std::from_chars(begin, middle, from);
  auto [q, e2] = std::from_chars(middle + 1, end, to);
  return e1 == std::errc() && p == middle && e2 == std::errc() && q == end;
}

std::string option_key(const std::string& key) {
  std::string name = key;
  for (char& c : name) c = c == '_' ? '-' : c;
  return name;
}

// A value in a message: its JSON, cut short (a value may be megabytes).
std::string brief(const nlohmann::json& v) {
  std::string text = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 60) text = text.substr(0, 60) + "...";
  return text;
}

bool is_scalar(const nlohmann::json& v) {
  return v.is_number() || v.is_string() || v.is_boolean();
}

}  // namespace

std::size_t Spec::size() const {
  if (axes.empty()) return 1;
  if (zip) return axes.front().values.size();
  std::size_t total = 1;
  for (const Axis& a : axes) total *= a.values.size();  // bounded by max_points when parsed
  return total;
}

nlohmann::json Spec::point(std::size_t i) const {
  nlohmann::json options = fixed;
  // Mixed radix, the last axis fastest (zip: the same index on every axis).
  for (std::size_t a = axes.size(); a-- > 0;) {
    const std::vector<nlohmann::json>& values = axes[a].values;
    if (zip) {
      options[axes[a].key] = values[i];
    } else {
      options[axes[a].key] = values[i % values.size()];
      i /= values.size();
    }
  }
  return options;
}

Spec spec_from_json(const nlohmann::json& doc) {
  if (!doc.is_object()) throw InputError("spec", "expected a table (object) at the top level");
  // A key is the field of an error line: one with a control character (a newline) is refused
  // here, shown escaped, so that no message of a spec ever spans two lines.
  const auto plain = [](const std::string& key) {
    return std::none_of(key.begin(), key.end(),
                        [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
  };
  for (const auto& [key, value] : doc.items()) {
    if (!plain(key))
      throw InputError("spec",
                       "the key \"" + files::printable(key) + "\" holds a control character");
    if (key != "solver" && key != "combine" && key != "options")
      throw InputError(key, "unknown key of a sweep spec (known: solver, combine, options)");
  }
  Spec spec;
  spec.as_given = doc;
  if (!doc.contains("solver")) throw InputError("solver", "missing (hard, soft or md)");
  if (!doc["solver"].is_string())
    throw InputError("solver", "expected a string, got " + type_name(doc["solver"]));
  spec.solver = doc["solver"].get<std::string>();
  if (doc.contains("combine")) {
    const nlohmann::json& c = doc["combine"];
    if (!c.is_string() || (c != "product" && c != "zip"))
      throw InputError("combine", "expected \"product\" or \"zip\", got " + brief(c));
    spec.zip = c == "zip";
  }
  const nlohmann::json options =
      doc.contains("options") ? doc["options"] : nlohmann::json::object();
  if (!options.is_object())
    throw InputError("options", "expected a table of options, got " + type_name(options));
  double total = 1;  // (as a double: a product of axes cannot overflow it)
  for (const auto& [raw_key, value] : options.items()) {
    if (!plain(raw_key))
      throw InputError("options",
                       "the key \"" + files::printable(raw_key) + "\" holds a control character");
    const std::string key = option_key(raw_key);
    const std::string field = "options." + raw_key;
    if (spec.fixed.contains(key) || std::any_of(spec.axes.begin(), spec.axes.end(),
                                                [&](const Axis& a) { return a.key == key; }))
      throw InputError(field, "given twice (as " + key + " with dashes and with underscores)");
    long long from = 0, to = 0;
    if (value.is_string() && parse_range(value.get<std::string>(), from, to)) {
      if (to < from) throw InputError(field, "range " + value.get<std::string>() + " has B < A");
      const double count = static_cast<double>(to) - static_cast<double>(from) + 1;
      if (count > static_cast<double>(max_points))
        throw InputError(field, "range " + value.get<std::string>() + " has more than " +
                                    std::to_string(max_points) + " values");
      Axis axis{key, {}};
      for (long long v = from;; ++v) {
        axis.values.emplace_back(v);
        if (v == to) break;
      }
      total *= count;
      spec.axes.push_back(std::move(axis));
    } else if (value.is_array()) {
      if (value.empty()) throw InputError(field, "empty list: an axis needs at least one value");
      Axis axis{key, {}};
      for (const nlohmann::json& item : value) {
        if (!is_scalar(item))
          throw InputError(field,
                           "an axis holds numbers, strings or booleans, got " + type_name(item));
        axis.values.push_back(item);
      }
      total *= static_cast<double>(axis.values.size());
      spec.axes.push_back(std::move(axis));
    } else if (is_scalar(value)) {
      spec.fixed[key] = value;
    } else {
      throw InputError(
          field,
          "expected a number, string, boolean, a list of them or \"A:B\", got " + type_name(value));
    }
  }
  if (spec.zip && !spec.axes.empty()) {
    const Axis& first = spec.axes.front();
    for (const Axis& a : spec.axes) {
      if (a.values.size() != first.values.size())
        throw InputError("options." + a.key,
                         "combine = \"zip\" needs axes of equal length (" + first.key + " has " +
                             std::to_string(first.values.size()) + ", " + a.key + " has " +
                             std::to_string(a.values.size()) + ")");
    }
    total = static_cast<double>(first.values.size());
  }
  if (total > static_cast<double>(max_points))
    throw InputError("options", "the spec has " + std::to_string(static_cast<long long>(total)) +
                                    " points, more than the maximum " + std::to_string(max_points) +
                                    " (split it)");
  return spec;
}

Spec parse_spec(const std::string& text, bool is_json) {
  nlohmann::json doc;
  if (is_json) {
    doc = files::parse_json(text, "spec");
  } else {
    try {
      if (toml_depth(text) > files::json_depth_limit)
        throw InputError(
            "spec", "nested deeper than " + std::to_string(files::json_depth_limit) + " levels");
      doc = from_toml(toml::parse(text), "");
    } catch (const toml::parse_error& e) {
      throw InputError("spec", "not valid TOML: line " + std::to_string(e.source().begin.line) +
                                   ": " + files::printable(e.description()));
    }
  }
  return spec_from_json(doc);
}

Spec read_spec(const std::string& path) {
  const std::string body = files::read_input(path, "spec", files::spec_limit);
  const std::size_t first = body.find_first_not_of(" \t\r\n");
  const bool is_json = (path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0) ||
                       (first != std::string::npos && body[first] == '{');
  return parse_spec(body, is_json);
}

}  // namespace restitution::sweep

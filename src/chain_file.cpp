#include "restitution/chain_file.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>
#include <vector>

#include "restitution/errors.hpp"
#include "restitution/files.hpp"

namespace restitution {
namespace {

// Text fit for a one-line message: control characters (a NUL among them) escaped, at most 40
// characters of it.
std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", u);
      out += escape;
    } else {
      out += c;
    }
  }
  if (text.size() > 40) out += "...";
  return out;
}

// A key the file gave, as a field name: quoted when it is empty or blank, so the error reads.
std::string key_name(std::string_view key) {
  if (key.find_first_not_of(' ') == std::string_view::npos) return '"' + std::string(key) + '"';
  return printable(key);
}

// What a value is, without printing it whole (a value can be megabytes or nested deeply).
std::string describe(const nlohmann::json& v) {
  if (v.is_string()) return "the string \"" + printable(v.get_ref<const std::string&>()) + "\"";
  if (v.is_array()) return "an array of " + std::to_string(v.size());
  if (v.is_object()) return "an object";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_null()) return "null";
  return printable(v.dump());
}

// Line and column (1-based) of a byte offset.
std::string position(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann's parser recurses once per level of nesting: a file nested 10^5 deep would overflow
// the stack. A chain file needs depth 2; deeper than this is refused before parsing.
constexpr int max_depth = 64;

void check_depth(std::string_view text, const std::string& source) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        throw InputError(source, "nested deeper than " + std::to_string(max_depth) + " levels at " +
                                     position(text, i));
      }
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

std::vector<double> number_array(const nlohmann::json& doc, const char* field) {
  const nlohmann::json& value = doc.at(field);
  if (!value.is_array()) {
    throw InputError(field, "must be an array of numbers, got " + describe(value));
  }
  std::vector<double> out;
  out.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].is_number()) {
      throw InputError(std::string(field) + "[" + std::to_string(i) + "]",
                       "must be a number, got " + describe(value[i]));
    }
    out.push_back(value[i].get<double>());
  }
  return out;
}

}  // namespace

Chain chain_from_json(const std::string& text, const std::string& source) {
  check_depth(text, source);
  nlohmann::json doc;
  // Keys of the top level, as they come: a key given twice is refused, not silently the last.
  std::set<std::string> keys;
  const nlohmann::json::parser_callback_t on_event =
      [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        if (event == nlohmann::json::parse_event_t::key && depth == 1) {
          const std::string& key = parsed.get_ref<const std::string&>();
          if (!keys.insert(key).second) throw InputError(key_name(key), "given twice in " + source);
        }
        return true;
      };
  try {
    doc = nlohmann::json::parse(text, on_event);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    const auto tag = what.find("] ");  // drop nlohmann's "[json.exception.parse_error.101] " tag
    what = tag == std::string::npos ? what : what.substr(tag + 2);
    const auto colon = what.find(": ");  // "parse error at line 1, column 5: ..."
    what = colon == std::string::npos ? "" : what.substr(colon + 2);
    // nlohmann quotes everything it read since the last token, which can be the whole file:
    // keep its last characters only.
    const auto last = what.find("; last read: '");
    if (last != std::string::npos && what.size() - last > 60)
      what = what.substr(0, last) + "; last read: '..." + what.substr(what.size() - 30);
    throw InputError(source, "malformed JSON at " + position(text, e.byte > 0 ? e.byte - 1 : 0) +
                                 (what.empty() ? "" : ": " + what));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, "malformed JSON: " + printable(e.what()));
  }
  if (!doc.is_object()) throw InputError(source, "must be a JSON object with a \"springs\" array");
  for (const auto& item : doc.items()) {
    if (item.key() != "springs" && item.key() != "masses" && item.key() != "spacing" &&
        item.key() != "name") {
      throw InputError(key_name(item.key()),
                       "unknown field in " + source + " (expected springs, masses, spacing, name)");
    }
  }
  if (!doc.contains("springs")) throw InputError("springs", "missing in " + source);
  Chain chain;
  chain.springs = number_array(doc, "springs");
  if (doc.contains("masses")) {
    chain.masses = number_array(doc, "masses");
    if (chain.masses.size() != chain.springs.size() + 1) {
      throw InputError("masses",
                       "has " + std::to_string(chain.masses.size()) + " entries, expected " +
                           std::to_string(chain.springs.size() + 1) + " (one more than springs)");
    }
  } else {
    chain.masses.assign(chain.springs.size() + 1, 1.0);
  }
  if (doc.contains("spacing")) {
    if (!doc["spacing"].is_number())
      throw InputError("spacing", "must be a number, got " + describe(doc["spacing"]));
    chain.spacing = doc["spacing"].get<double>();
  }
  if (doc.contains("name") && !doc["name"].is_string())
    throw InputError("name", "must be a string, got " + describe(doc["name"]));
  chain.name = doc.contains("name") ? doc["name"].get<std::string>() : source;
  validate(chain);
  return chain;
}

Chain chain_from_file(const std::filesystem::path& path) {
  // files.hpp: a regular file only (a FIFO or /dev/zero is refused before anything is read),
  // at most max_chain_file_bytes, noted as an input of the run (no output may replace it).
  const std::string text = files::read_input(path, "--chain", max_chain_file_bytes);
  return chain_from_json(text, path.filename().string());
}

}  // namespace restitution

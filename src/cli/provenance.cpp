#include "provenance.hpp"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <ctime>
#include <string>
#include <vector>

#include "restitution/threads.hpp"
#include "restitution/version.hpp"

namespace restitution::cli {
namespace {

// A command-line value as JSON: an integer, a number, a list ("[a,b]", CLI11's default string of
// a vector), or the string itself.
nlohmann::json typed(const std::string& text) {
  if (text.size() >= 2 && text.front() == '[' && text.back() == ']') {
    nlohmann::json list = nlohmann::json::array();
    std::string item;
    for (char c : text.substr(1, text.size() - 2) + ",") {
      if (c != ',') {
        item += c;
      } else if (!item.empty()) {
        list.push_back(typed(item));
        item.clear();
      }
    }
    return list;
  }
  long long integer = 0;
  const char* end = text.data() + text.size();
  if (!text.empty()) {
    auto [p, ec] = std::from_chars(text.data(), end, integer);
    if (ec == std::errc() && p == end) return integer;
    double number = 0;
    auto [q, ec2] = std::from_chars(text.data(), end, number);
    if (ec2 == std::errc() && q == end) return number;
  }
  return text;
}

}  // namespace

nlohmann::json params_json(const CLI::App& app) {
  nlohmann::json params = nlohmann::json::object();
  const auto add = [&](const CLI::Option* o) {
    const std::string name = o->get_single_name();
    if (name.empty() || name == "help" || name == "json" || name == "jsonl" || name == "version")
      return;
    if (o->get_expected_min() == 0) {  // a flag
      params[name] = o->count() > 0;
      return;
    }
    if (o->count() > 0) {
      const std::vector<std::string>& r = o->results();
      if (r.size() == 1 && o->get_expected_max() <= 1) {
        params[name] = typed(r.front());
      } else {
        nlohmann::json list = nlohmann::json::array();
        for (const std::string& s : r) list.push_back(typed(s));
        params[name] = list;
      }
      return;
    }
    const std::string fallback = o->get_default_str();
    params[name] = fallback.empty() ? nlohmann::json(nullptr) : typed(fallback);
  };
  for (const CLI::Option* o : app.get_options()) add(o);
  params["threads"] = max_threads();  // the global option, resolved (0 means all cores)
  return params;
}

}  // namespace restitution::cli

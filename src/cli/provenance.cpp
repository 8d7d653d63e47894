#include "provenance.hpp"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <ctime>
#include <string>
#include <vector>

#include "build_info.hpp"
#include "git_hash.hpp"
#include "restitution/threads.hpp"
#include "restitution/version.hpp"

namespace restitution::cli {
namespace {

std::vector<std::string> invocation;
std::string started;

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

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

std::string host_name() {
  char buffer[256] = {};
  if (gethostname(buffer, sizeof buffer - 1) != 0) return "unknown";
  return buffer;
}

void record_invocation(int argc, const char* const* argv) {
  invocation.assign(argv, argv + argc);
  started = utc_now();
}

nlohmann::json provenance_json() {
  return {{"version", version},
          {"git_hash", RESTITUTION_GIT_HASH},
          {"compiler", build_compiler},
          {"build_type", build_type},
          {"flags", build_flags},
          {"isa", instruction_set()},
          {"argv", invocation},
          {"host", host_name()},
          {"start_time", started.empty() ? utc_now() : started}};
}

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

nlohmann::json resumed_params(const CheckpointInfo& info) {
  nlohmann::json params = {{"n", info.chain.size()},
                           {"velocity", info.velocity},
                           {"solver", info.spectrum_solver},
                           {"max-impacts", info.max_impacts}};
  for (const char* unknown : {"preset", "k", "ratio", "seed", "spread", "mass-spread", "chain"})
    params[unknown] = nullptr;
  return params;
}

std::string provenance_comment() {
  std::string text;
  const nlohmann::json p = provenance_json();  // (items() of a temporary would dangle)
  for (const auto& [key, value] : p.items())
    text +=
        "# " + key + ": " + (value.is_string() ? value.get<std::string>() : value.dump()) + "\n";
  return text;
}

}  // namespace restitution::cli

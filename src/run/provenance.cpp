#include "provenance.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <vector>

#include "build_info.hpp"
#include "git_hash.hpp"
#include "restitution/version.hpp"

namespace restitution::run {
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

std::string version_text() {
  return std::string(version) + " (" + RESTITUTION_GIT_HASH + ")";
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

std::string provenance_comment() {
  std::string text;
  const nlohmann::json p = provenance_json();  // (items() of a temporary would dangle)
  for (const auto& [key, value] : p.items())
    text +=
        "# " + key + ": " + (value.is_string() ? value.get<std::string>() : value.dump()) + "\n";
  return text;
}

}  // namespace restitution::run

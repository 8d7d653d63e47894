#pragma once
// Where a result came from: the build (version, commit, compiler, flags, instruction set), the
// command line and the machine. JSON `provenance`, CSV comment heads and a sweep store's meta.
#include <nlohmann/json.hpp>
#include <string>

namespace restitution::run {

// Called once at startup: the command line and the start time that provenance_json() reports.
void record_invocation(int argc, const char* const* argv);

// This machine's name ("unknown" when it has none).
std::string host_name();

// "0.1.0 (<commit>)": the version and the commit built ("-dirty" with uncommitted changes).
std::string version_text();

// version, git_hash, compiler, build_type, flags, isa, argv, host, start_time (UTC, ISO 8601).
nlohmann::json provenance_json();

// The provenance as "# key: value" lines for the head of a CSV file.
std::string provenance_comment();

}  // namespace restitution::run

#include "point.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include "app.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "provenance.hpp"
#include "restitution/chain_file.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/threads.hpp"
#include "sweep/canonical.hpp"

namespace restitution::cli {
namespace {

// A parent app holding one solver subcommand, as app.cpp builds it.
struct Parsed {
  CLI::App parent{"restitution", "restitution"};
  std::unique_ptr<Command> command;

  explicit Parsed(const std::string& solver) {
    parent.option_defaults()->always_capture_default();
    parent.require_subcommand(1);
    if (solver == "hard") command = make_hard_command(parent);
    if (solver == "soft") command = make_soft_command(parent);
    if (solver == "md") command = make_md_command(parent);
    if (solver == "collide") command = make_collide_command(parent);
    if (!command) {
      std::string known;
      for (const std::string& s : sweep_solvers()) known += (known.empty() ? "" : ", ") + s;
      throw InputError("solver", "'" + solver + "' is not a solver a sweep runs (" + known + ")");
    }
  }

  void parse(const std::string& solver, const std::vector<std::string>& arguments) {
    std::vector<const char*> argv{"restitution", solver.c_str()};
    for (const std::string& a : arguments) argv.push_back(a.c_str());
    parent.parse(static_cast<int>(argv.size()), argv.data());
  }
};

// "--zeta" (a flag) or "zeta" (a library parameter) as the spec's key.
std::string spec_field(const CLI::App& app, const std::string& field) {
  std::string key = field.rfind("--", 0) == 0 ? field.substr(2) : field;
  for (char& c : key) c = c == '_' ? '-' : c;
  if (!key.empty() && app.get_option_no_throw("--" + key) != nullptr) return "options." + key;
  return "options";
}

// A chain file's identity: the SHA-256 of the canonical JSON of the chain it holds (masses,
// springs, spacing, name), not of its bytes: editing the chain makes new state points, while
// reformatting the file (whitespace, key order, 1.0 for 1) keeps them. Read once per version
// of the file (its inode, size and modification time): a plan of 10^6 points on one file
// parses it once. InputError naming the spec's key when the file is not a chain.
std::string chain_digest(const std::string& key, const std::string& path) {
  using Version = std::tuple<std::string, dev_t, ino_t, off_t, long long, long long>;
  static std::mutex mutex;
  static std::map<Version, std::string> known;
  struct stat info {};
  const bool seen = ::stat(path.c_str(), &info) == 0;
  const Version version{path,
                        info.st_dev,
                        info.st_ino,
                        info.st_size,
                        info.st_mtim.tv_sec * 1'000'000'000LL + info.st_mtim.tv_nsec,
                        info.st_ctim.tv_sec * 1'000'000'000LL + info.st_ctim.tv_nsec};
  if (seen) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = known.find(version); it != known.end()) return it->second;
  }
  Chain chain;
  try {
    chain = chain_from_file(path);
  } catch (const InputError& e) {  // (its field is a key of the file, or the file's name)
    const bool named = e.field() == std::filesystem::path(path).filename().string();
    throw InputError("options." + key,
                     files::shown(path) + ": " + (named ? "" : e.field() + ": ") + e.message());
  }
  const std::string digest = sweep::sha256_hex(sweep::canonical_json({{"masses", chain.masses},
                                                                      {"springs", chain.springs},
                                                                      {"spacing", chain.spacing},
                                                                      {"name", chain.name}}));
  if (seen) {
    const std::lock_guard<std::mutex> lock(mutex);
    known[version] = digest;
  }
  return digest;
}

nlohmann::json state_of(const std::string& solver, const CLI::App& app) {
  nlohmann::json options = params_json(app);
  for (auto it = options.begin(); it != options.end();) {
    it = is_run_option(it.key()) ? options.erase(it) : std::next(it);
  }
  nlohmann::json state = {{"solver", solver}, {"options", options}};
  // The contents of the chain files the point reads, beside their paths (a point without one
  // has no "chain_files" key: its identity is what it always was).
  nlohmann::json digests = nlohmann::json::object();
  for (const char* key : {"chain", "other-chain"}) {
    const CLI::Option* option = app.get_option_no_throw(std::string("--") + key);
    if (option != nullptr && option->count() > 0 && !option->results().empty())
      digests[key] = chain_digest(key, option->results().front());
  }
  if (!digests.empty()) state["chain_files"] = digests;
  return state;
}

}  // namespace

const std::vector<std::string>& sweep_solvers() {
  static const std::vector<std::string> solvers{"hard", "soft", "md", "collide"};
  return solvers;
}

bool is_run_option(const std::string& key) {
  static const std::vector<std::string> run{
      "json",      "jsonl",        "help",      "threads",    "record",           "out",
      "force",     "modes",        "record-dt", "checkpoint", "checkpoint-every", "resume",
      "zeta-scan", "velocity-scan"};
  return std::find(run.begin(), run.end(), key) != run.end();
}

std::vector<std::string> point_arguments(const nlohmann::json& given) {
  std::vector<std::string> args;
  for (const auto& [key, value] : given.items()) {
    if (value.is_boolean()) {
      if (value.get<bool>()) args.push_back("--" + key);
    } else if (value.is_number()) {
      args.push_back("--" + key);
      args.push_back(value.is_number_integer() ? value.dump() : format_number(value.get<double>()));
    } else if (value.is_string()) {
      args.push_back("--" + key);
      args.push_back(value.get<std::string>());
    } else {
      throw InputError("options." + key, "expected a number, string or boolean, got " +
                                             std::string(value.type_name()));
    }
  }
  return args;
}

nlohmann::json resolve_point(const std::string& solver, const nlohmann::json& given) {
  Parsed p(solver);
  const CLI::App& app = *p.command->app();
  for (const auto& [key, value] : given.items()) {
    if (is_run_option(key))
      throw InputError("options." + key,
                       "is not available in a sweep (each point's result is its stored JSON; "
                       "a sweep runs one thread per solver)");
    if (app.get_option_no_throw("--" + key) == nullptr)
      throw InputError("options." + key, "is not an option of `" + solver + "` (restitution " +
                                             solver + " --help lists them)");
  }
  try {
    p.parse(solver, point_arguments(given));
  } catch (const CLI::ParseError& e) {
    // Which key: the first that its parser refuses on its own.
    for (const auto& [key, value] : given.items()) {
      Parsed alone(solver);
      try {
        alone.parse(solver, point_arguments(nlohmann::json{{key, value}}));
      } catch (const CLI::ParseError& single) {
        throw InputError("options." + key, one_line(single.what()));
      }
    }
    throw InputError("options", one_line(e.what()));
  }
  try {
    p.command->check();
  } catch (const InputError& e) {
    throw InputError(spec_field(app, e.field()), e.message());
  }
  return state_of(solver, app);
}

PointOutcome solve_point(const std::string& solver, const nlohmann::json& given) {
  PointOutcome out;
  const int threads_before = max_threads();
  set_max_threads(1);
  struct Restore {
    int threads;
    ~Restore() { set_max_threads(threads); }
  } restore{threads_before};
  Parsed p(solver);
  nlohmann::json doc;
  int code = 0;
  try {
    std::vector<std::string> args = point_arguments(given);
    args.emplace_back("--json");
    try {
      p.parse(solver, args);
    } catch (const CLI::ParseError&) {
      resolve_point(solver, given);  // the one line naming the key
      throw;
    }
    out.state = state_of(solver, *p.command->app());
    const Capture capture(&doc);
    code = p.command->run();
  } catch (const InputError& e) {
    out.error = error_line(*p.command->app(), e);
    return out;
  } catch (const CLI::ParseError& e) {
    out.error = one_line(e.what());
    return out;
  } catch (const Interrupted&) {
    out.status = PointOutcome::Status::interrupted;
    return out;
  } catch (const std::exception& e) {
    out.error = one_line(std::string("internal: ") + e.what());
    return out;
  }
  if (code == 130 || (doc.is_object() && doc.value("stop_reason", "") == "interrupted")) {
    out.status = PointOutcome::Status::interrupted;
    return out;
  }
  if (!doc.is_object()) {
    out.error = "internal: the solver printed no result (exit code " + std::to_string(code) + ")";
    return out;
  }
  // The keys about the process rather than the point: threads_used is the most threads any run
  // of this process used so far (a Python session's earlier runs count).
  out.timing = doc.contains("timing") ? doc["timing"] : nlohmann::json::object();
  if (doc.contains("threads_used")) out.timing["threads_used"] = doc["threads_used"];
  for (const char* key : {"timing", "peak_memory_mb", "provenance", "threads_used"}) doc.erase(key);
  out.result = std::move(doc);
  out.status = PointOutcome::Status::done;
  return out;
}

}  // namespace restitution::cli

#include "chain_fields.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <chrono>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>

#include "restitution/chain_file.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/thermal.hpp"
#include "restitution/threads.hpp"
#include "restitution/version.hpp"
#include "run/canonical.hpp"

namespace restitution::run {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// A number written as JSON the way the first layout's params did: integral values as integers.
nlohmann::json plain(const nlohmann::json& v) {
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isfinite(x) && std::floor(x) == x && std::abs(x) < 9007199254740992.0)
      return static_cast<long long>(x);
  }
  return v;
}

}  // namespace

PointField number_field(std::string name, double fallback, double lo, double hi, bool lo_closed,
                        bool hi_closed) {
  PointField f;
  f.name = std::move(name);
  f.type = FieldType::number;
  f.fallback = fallback;
  f.lo = lo;
  f.hi = hi;
  f.lo_closed = lo_closed;
  f.hi_closed = hi_closed;
  return f;
}

PointField count_field(std::string name, std::uint64_t fallback, double lo, double hi) {
  PointField f;
  f.name = std::move(name);
  f.type = FieldType::count;
  f.fallback = fallback;
  f.lo = lo;
  f.hi = hi;
  return f;
}

PointField word_field(std::string name, nlohmann::json fallback, std::vector<std::string> choices) {
  PointField f;
  f.name = std::move(name);
  f.type = FieldType::text;
  f.fallback = std::move(fallback);
  f.choices = std::move(choices);
  return f;
}

std::vector<PointField> chain_fields() {
  PointField file = word_field("chain", nullptr, {});
  file.file = true;
  PointField threads = count_field("threads", 0, 0, 1024);
  threads.role = FieldRole::run;
  threads.fallback = nullptr;
  threads.group = "Run";
  std::vector<PointField> f{
      word_field("preset", "homogeneous", {"homogeneous", "cushioned", "random"}),
      count_field("n", 100, 2, 100'000'000),
      number_field("k", 1.0, 0, inf, false, false),
      number_field("ratio", 0.2, 0, 1, false, true),
      count_field("seed", 1),
      number_field("spread", 0.5, 0, 1, true, false),
      number_field("mass-spread", 0.0, 0, 1, true, false),
      file,
      word_field("solver", "auto", enum_names<SpectrumSolver>()),
      threads};
  for (PointField& x : f)
    if (x.group.empty()) x.group = "Chain";
  return f;
}

PointField& field_named(std::vector<PointField>& fields, const std::string& name) {
  for (PointField& f : fields)
    if (f.name == name) return f;
  throw std::logic_error("no field '" + name + "'");
}

void describe(std::vector<PointField>& fields, const std::string& name, std::string help,
              std::string group) {
  PointField& f = field_named(fields, name);
  f.help = std::move(help);
  if (!group.empty()) f.group = std::move(group);
}

void check_chain(const PointOptions& p) {
  spectrum_solver_of(p);
  if (p.given("chain")) {
    for (const char* preset_field : {"preset", "n", "k", "ratio", "seed", "spread", "mass-spread"})
      if (p.given(preset_field))
        throw InputError(preset_field,
                         "cannot be given with --chain (a chain file is the whole "
                         "chain)");
    return;
  }
  const std::string& preset = p.text("preset");
  auto only_for = [&](const char* field, const char* wanted) {
    if (p.given(field) && preset != wanted) {
      throw InputError(field, std::string("applies only to --preset ") + wanted +
                                  " (got --preset " + preset + ")");
    }
  };
  only_for("k", "homogeneous");
  only_for("ratio", "cushioned");
  only_for("seed", "random");
  only_for("spread", "random");
  only_for("mass-spread", "random");
}

Chain build_chain(const PointOptions& p) {
  check_chain(p);
  if (!p.is_null("chain")) return chain_from_file(p.text("chain"));
  const std::string& preset = p.text("preset");
  try {
    if (preset == "cushioned") return cushioned(p.size("n"), p.number("ratio"));
    if (preset == "random")
      return random_chain(p.size("n"), p.count("seed"), p.number("spread"),
                          p.number("mass-spread"));
    return homogeneous(p.size("n"), p.number("k"));
  } catch (const InputError& e) {  // the presets name their parameters; a point names its fields
    throw InputError(e.field() == "mass_spread" ? "mass-spread" : e.field(), e.message());
  }
}

SpectrumSolver spectrum_solver_of(const PointOptions& p) {
  return from_string<SpectrumSolver>(p.text("solver"), "solver");
}

std::string preset_field(const PointOptions& p, const std::string& field) {
  const bool other = field.rfind("other_", 0) == 0;
  const std::string what = other ? field.substr(6) : field;
  if (what != "springs" && what != "masses") return {};
  const auto given = [&](const char* name) { return p.values().contains(name) && p.given(name); };
  std::string preset = given("preset") ? p.text("preset") : "homogeneous";
  // Chain B is A's mirror image unless an other-* field builds it (collide).
  bool built = false;
  if (other) {
    if (given("other-chain")) return {};
    built = given("other-preset") || given("other-n") || given("other-k") || given("other-ratio") ||
            given("other-seed");
    if (given("other-preset")) preset = p.text("other-preset");
  }
  if (given("chain") && !built) return {};
  const auto own = [&](const char* name, const char* other_name) {
    return std::string(built && given(other_name) ? other_name : name);
  };
  if (what == "masses") return preset == "random" ? "mass-spread" : "";
  if (preset == "cushioned") return own("ratio", "other-ratio");
  if (preset == "random") return "spread";
  return own("k", "other-k");
}

std::string chain_file_digest(const std::string& key, const std::string& path) {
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
    throw InputError(key,
                     files::shown(path) + ": " + (named ? "" : e.field() + ": ") + e.message());
  }
  const std::string digest = run::sha256_hex(run::canonical_json({{"masses", chain.masses},
                                                                  {"springs", chain.springs},
                                                                  {"spacing", chain.spacing},
                                                                  {"name", chain.name}}));
  if (seen) {
    const std::lock_guard<std::mutex> lock(mutex);
    known[version] = digest;
  }
  return digest;
}

std::vector<PointField> thermal_fields() {
  std::vector<PointField> f{word_field("initial", "cold", {"cold", "thermal"}),
                            number_field("temperature", 0.0, 0, inf, true, false),
                            count_field("thermal-seed", 1),
                            count_field("samples", 1, 1, static_cast<double>(max_thermal_samples))};
  const std::string group = "Thermal initial state";
  describe(f, "initial",
           "Initial state: cold (the paper's: unstrained, at rest inside) or thermal (every "
           "internal mode from the canonical ensemble at --temperature; conventions.md)",
           group);
  describe(f, "temperature",
           "Temperature T of the thermal state, k_B = 1 (m a^2/t0^2, = m v_c^2 at v_c = 1)", group);
  describe(f, "thermal-seed", "Seed of the thermal draws (default 1; --seed is the random chain's)",
           group);
  describe(f, "samples",
           "Independent draws, seeds S .. S + N - 1: their eta statistics (with --out: "
           "thermal_samples.csv and a histogram)",
           group);
  return f;
}

void check_thermal(const PointOptions& p) {
  if (!thermal(p)) {
    for (const char* field : {"temperature", "thermal-seed", "samples"}) {
      if (p.given(field)) throw InputError(field, "needs --initial thermal");
    }
    return;
  }
  if (!p.given("temperature"))
    throw InputError("temperature", "--initial thermal needs a temperature");
}

nlohmann::json thermal_json(const PointOptions& p) {
  if (!thermal(p)) return {{"initial", "cold"}};
  return {{"initial", "thermal"},
          {"temperature", p.number("temperature")},
          {"thermal_seed", p.count("thermal-seed")}};
}

PointField run_field(std::string name, FieldType type, nlohmann::json fallback,
                     std::vector<std::string> choices) {
  PointField f;
  f.name = std::move(name);
  f.type = type;
  f.fallback = std::move(fallback);
  f.choices = std::move(choices);
  f.role = FieldRole::run;
  if (type == FieldType::number) {
    f.lo = 0;
    f.lo_closed = false;
  }
  return f;
}

nlohmann::json units_json(double velocity) {
  // t0 is the unit the springs (m/t0^2) and the velocity (a/t0) are given in; it is a/v_c only
  // when v_c is 1 in it.
  const std::string time = velocity == 1.0
                               ? std::string("t0 = a/v_c")
                               : fmt::format(
                                     "t0, the unit of the inputs (springs m/t0^2, velocity a/t0): "
                                     "v_c = {:.17g} a/t0, so a/v_c = {:.17g} t0",
                                     velocity, 1.0 / velocity);
  return {{"time", time},       {"length", "a"},          {"mass", "m"},
          {"velocity", "a/t0"}, {"energy", "m a^2/t0^2"}, {"spring", "m/t0^2"}};
}

nlohmann::json metadata(const PointOptions& p, const Chain& chain, double velocity) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [key, value] : p.values().items()) params[key] = plain(value);
  params["threads"] = max_threads();  // the global option, resolved (0 means all cores)
  return {{"schema_version", json_schema_version},
          {"params", params},
          {"chain", chain.name},
          {"velocity", velocity},
          {"version", version},
          {"units", units_json(velocity)}};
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

double Stopwatch::now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double Stopwatch::seconds() const {
  return now() - start_;
}

}  // namespace restitution::run

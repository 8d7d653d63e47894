// The `collide` solver's point: two chains colliding head-on (collide.hpp), chain A from the
// chain fields, chain B from the other-* fields or A's mirror image, cold or thermal.
#include "restitution/collide.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <limits>
#include <ostream>

#include "chain_fields.hpp"
#include "restitution/chain_file.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/io.hpp"
#include "restitution/thermal.hpp"
#include "run_support.hpp"
#include "solvers.hpp"

namespace restitution::run {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// The other-* fields that build chain B from a preset (other-chain is B's file).
constexpr const char* other_preset_fields[] = {"other-preset", "other-n", "other-k", "other-ratio",
                                               "other-seed"};

std::vector<PointField> collide_fields() {
  std::vector<PointField> f = chain_fields();
  // Chain B, with the chain fields' types and ranges; none given: B is A's mirror image.
  f.push_back(word_field("other-preset", "homogeneous", {"homogeneous", "cushioned", "random"}));
  f.push_back(count_field("other-n", 100, 2, 100'000'000));
  f.push_back(number_field("other-k", 1.0, 0, inf, false, false));
  f.push_back(number_field("other-ratio", 0.2, 0, 1, false, true));
  f.push_back(count_field("other-seed", 1, 0, 1.9e19));
  f.push_back(word_field("other-chain", nullptr, {}));
  // The speeds: either may be 0, their sum (the closing speed) may not (check_collide).
  f.push_back(number_field("velocity", 1.0, 0, inf, true, false));
  f.push_back(number_field("other-velocity", 0.0, 0, inf, true, false));
  f.push_back(count_field("max-impacts", 0, 0, 1.9e19));  // 0: automatic (collide.hpp)
  for (PointField& t : thermal_fields()) f.push_back(t);
  f.push_back(run_field("record", FieldType::list, nlohmann::json::array(), {"impacts", "modes"}));
  f.push_back(run_field("out", FieldType::text, "out"));
  f.push_back(run_field("force", FieldType::flag, false));
  for (const char* b :
       {"other-preset", "other-n", "other-k", "other-ratio", "other-seed", "other-chain"})
    field_named(f, b).group = "Chain B";
  field_named(f, "other-chain").file = true;
  describe(f, "out", "Directory for --record files (default out/)");
  describe(f, "force", "Write into --out even if it holds files (they are overwritten)");
  return f;
}

bool other_built(const PointOptions& p) {
  for (const char* name : other_preset_fields)
    if (p.given(name)) return true;
  return false;
}

void check_collide(const PointOptions& p) {
  check_chain(p);
  check_thermal(p);
  const bool records = !p.list("record").empty();
  if (sampling(p) && records)
    throw InputError("record", "applies to one draw, not to --samples (use --out alone)");
  if (p.given("out") && !records && !sampling(p))
    throw InputError("out", "needs --record (or --samples)");
  if (!(p.number("velocity") + p.number("other-velocity") > 0))
    throw InputError("velocity", "the chains must approach: --velocity + --other-velocity > 0");
  if (p.given("other-chain")) {
    for (const char* name : other_preset_fields)
      if (p.given(name))
        throw InputError(name, "excludes other-chain (a chain file is the whole chain B)");
  }
  const std::string& preset = p.given("other-preset") ? p.text("other-preset") : p.text("preset");
  const auto only_for = [&](const char* name, const char* wanted) {
    if (p.given(name) && preset != wanted)
      throw InputError(name, std::string("applies only to preset ") + wanted +
                                 " for chain B (got " + preset + ")");
  };
  only_for("other-k", "homogeneous");
  only_for("other-ratio", "cushioned");
  only_for("other-seed", "random");
  if (p.given("chain") && !p.given("other-chain") && !p.given("other-preset") && other_built(p))
    throw InputError("other-preset", "is needed for chain B when chain A is a file");
}

// B: its file; else A's preset and parameters with the other-* given in their place; else A's
// mirror image, the one chain B that makes the collision symmetric about the contact (B's first
// mass touches, A's last: conventions.md), so equal to a hard wall for any A.
Chain other_chain(const PointOptions& p, const Chain& a) {
  if (p.given("other-chain")) return chain_from_file(p.text("other-chain"));
  if (!other_built(p)) return reversed(a);
  const auto own = [&](const char* other, const char* name) {
    return p.given(other) ? other : name;
  };
  const std::string& preset = p.text(own("other-preset", "preset"));
  const std::size_t n = p.size(own("other-n", "n"));
  try {
    if (preset == "cushioned") return cushioned(n, p.number(own("other-ratio", "ratio")));
    if (preset == "random")
      return random_chain(n, p.count(own("other-seed", "seed")), p.number("spread"),
                          p.number("mass-spread"));
    return homogeneous(n, p.number(own("other-k", "k")));
  } catch (const InputError& e) {  // the presets name their parameters; B's are other-*
    throw InputError("other-" + (e.field() == "mass_spread" ? "mass-spread" : e.field()),
                     e.message());
  }
}

const files::OutputRule csv_rule{"out", "CSV file", true, nullptr};

void write_impacts(const std::filesystem::path& path, const CollideResult& r,
                   const std::string& comment) {
  files::AtomicFile file(path, csv_rule);
  std::ostream& out = file.out();
  out << comment;
  out << "p,t_p[t0],dt_p[t0],w_p[a/t0],J_p[m a/t0]\n";
  out.precision(17);
  for (std::size_t i = 0; i < r.impact_times.size(); ++i) {
    out << i + 1 << ',' << r.impact_times[i] << ',';
    if (i + 1 < r.impact_times.size()) {
      out << r.impact_times[i + 1] - r.impact_times[i];
    } else {
      out << "nan";
    }
    out << ',' << r.impact_speeds[i] << ',' << r.impact_impulses[i] << '\n';
  }
  file.commit();
}

void write_modes(const std::filesystem::path& path, const std::vector<double>& omega,
                 const std::vector<double>& energy, const std::string& comment) {
  files::AtomicFile file(path, csv_rule);
  std::ostream& out = file.out();
  out << comment;
  out << "j,omega_j[1/t0],E_j[m a^2/t0^2]\n";
  out.precision(17);
  for (std::size_t j = 0; j < energy.size(); ++j)
    out << j + 1 << ',' << omega[j] << ',' << energy[j] << '\n';
  file.commit();
}

// The record policy: which files record names, in out.
void write_records(const PointOptions& p, const RunContext& ctx, const CollideResult& r) {
  if (p.list("record").empty()) return;
  const std::filesystem::path dir = record_directory(p.text("out"), p.flag("force"));
  if (p.has("record", "impacts")) write_impacts(dir / "impacts.csv", r, ctx.csv_comment);
  if (p.has("record", "modes")) {
    write_modes(dir / "final_modes_a.csv", r.omega_a, r.mode_energies_a, ctx.csv_comment);
    write_modes(dir / "final_modes_b.csv", r.omega_b, r.mode_energies_b, ctx.csv_comment);
  }
}

RunOutcome run_collide(const PointOptions& p, const RunContext& ctx) {
  check_collide(p);
  const Chain a = build_chain(p);
  const Chain b = other_chain(p, a);
  const double velocity = p.number("velocity"), other_velocity = p.number("other-velocity");
  const SpectrumSolver solver = spectrum_solver_of(p);
  CollideOptions o;
  o.velocity = velocity;
  o.other_velocity = other_velocity;
  o.max_impacts = p.size("max-impacts");
  if (thermal(p)) {
    o.temperature = p.number("temperature");
    o.seed = p.count("thermal-seed");
  }
  if (sampling(p)) {
    // Tasaki's M and v_c for two chains: the reduced mass and the closing speed.
    const double ma = a.total_mass(), mb = b.total_mass();
    nlohmann::json base = metadata(p, a, velocity + other_velocity);
    base["solver"] = "collide";
    base["other_chain"] = b.name;
    return thermal_samples_outcome(
        p, ctx, a, ma * mb / (ma + mb), velocity + other_velocity, std::move(base),
        [&](std::uint64_t seed) {
          CollideOptions one = o;
          one.seed = seed;
          const CollideResult r = collide(a, b, one, solver);
          return ThermalDraw{r.eta, r.restitution_coefficient, r.collisions, r.stop_reason};
        });
  }
  const std::unique_ptr<Observer> progress =
      observer_for(ctx, "collide", velocity + other_velocity);
  const Stopwatch clock;
  const CollideResult r = collide(a, b, o, solver, progress.get());
  const double seconds = clock.seconds();
  write_records(p, ctx, r);
  RunOutcome out;
  out.stop_reason = r.stop_reason;
  nlohmann::json doc = to_json(r);
  doc.update(metadata(p, a, velocity));
  doc["other_chain"] = b.name;
  doc["other_velocity"] = other_velocity;
  doc.update(thermal_json(p));
  doc["timing"] = {{"collide_s", seconds}};
  out.doc = std::move(doc);
  out.summary =
      fmt::format("collide: A = {} at v_A = {}, B = {} at v_B = {}{}\n", a.name, velocity, b.name,
                  other_velocity,
                  thermal(p) ? fmt::format(" (thermal, T = {})", p.number("temperature")) : "") +
      summary_text(r) + fmt::format("  time: {:.3f} s\n", seconds);
  return out;
}

}  // namespace

Solver collide_solver() {
  Solver s;
  s.name = "collide";
  s.summary = "two chains colliding head-on, exact normal-mode dynamics";
  s.docs = OptionGroup::collide;
  s.description =
      "Two chains colliding head-on, solved exactly (conventions.md, \"Beyond the paper\"):\n"
      "chain A (the chain options) moving right at --velocity, chain B moving left at\n"
      "--other-velocity, each evolving in its own normal modes; every contact is an elastic\n"
      "collision of A's last and B's first mass. Reports the coefficient of restitution e of\n"
      "the c.m. velocities and eta = e^2.\n"
      "Chain B: without --other-preset, -n, -k, -ratio, -seed and -chain, A's mirror image (A's\n"
      "masses and springs in reverse order, so B's first mass is A's last): the collision is\n"
      "then symmetric, and a cold one gives at any speeds the eta of A's last mass hitting a\n"
      "hard wall (`hard` on A reversed; for a symmetric chain, on A). With --other-chain, that\n"
      "file's chain, its first mass at the contact; with the other options above, the preset\n"
      "they and A's other options make, its first mass at the contact.";
  s.footer =
      "Examples:\n"
      "  restitution collide --n 100                        A and its mirror image (= a hard "
      "wall)\n"
      "  restitution collide --n 100 --other-n 200 --json   St Venant: e -> n_A / n_B\n"
      "Units: m = a = 1; times in t0. Exit codes as for `hard`.";
  s.sweeps = true;
  s.checkpoints = false;
  s.fields = collide_fields();
  s.check = check_collide;
  s.run = run_collide;
  return s;
}

}  // namespace restitution::run

// The `md` solver's point: molecular dynamics of a chain (md.hpp) against a hard, soft or
// well wall, with any bond, cold or thermal; its records, the exact solver beside it
// (--compare) and the scan of eta over log-spaced speeds (--velocity-scan).
#include "restitution/md.hpp"

#include <fmt/core.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "chain_fields.hpp"
#include "restitution/errors.hpp"
#include "restitution/exact.hpp"
#include "restitution/files.hpp"
#include "restitution/io.hpp"
#include "restitution/observer.hpp"
#include "restitution/recorders.hpp"
#include "restitution/schema.hpp"
#include "restitution/vocabulary.hpp"
#include "run_support.hpp"
#include "scan.hpp"
#include "solvers.hpp"

namespace restitution::run {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// A number the CLI checks as finite in (lo, inf): positive and finite unless told.
PointField number(std::string name, double fallback, double lo = 0.0) {
  return number_field(std::move(name), fallback, lo, infinity, false, false);
}

std::vector<PointField> md_fields() {
  std::vector<PointField> f = chain_fields();
  f.push_back(word_field("integrator", "velocity-verlet", enum_names<Integrator>()));
  f.push_back(number("dt", 0.0));
  f.push_back(word_field("wall", "hard", enum_names<WallKind>()));
  f.push_back(number("zeta", 0.0));
  f.push_back(word_field("impact", "auto", enum_names<ImpactRule>()));
  f.push_back(number("velocity", 1.0));
  f.push_back(number("duration", 0.0));
  f.push_back(word_field("bond", "harmonic", enum_names<BondKind>()));
  f.push_back(number("alpha", 0.0, -infinity));
  f.push_back(number("beta", 0.0, -infinity));
  for (const char* name : {"toda-a", "toda-b", "epsilon", "hertz-k"})
    f.push_back(number(name, 0.0));
  f.push_back(run_field("velocity-scan", FieldType::text, nullptr));
  for (PointField& t : thermal_fields()) f.push_back(t);
  PointField compare;
  compare.name = "compare";
  compare.type = FieldType::flag;
  compare.fallback = false;
  f.push_back(compare);
  f.push_back(
      run_field("record", FieldType::list, nlohmann::json::array(), {"impacts", "trajectory"}));
  f.push_back(run_field("out", FieldType::text, "out"));
  f.push_back(run_field("force", FieldType::flag, false));
  f.push_back(run_field("record-dt", FieldType::number, 0.0));
  describe(f, "compare", "Also run the exact normal-mode solver and report the difference");
  describe(f, "record",
           "Records to write into --out: impacts (impacts.csv; soft walls: contact starts), "
           "trajectory (trajectory.csv: x_i(t))");
  describe(f, "out", "Directory for --record files (default out/)");
  describe(f, "force", "Write into --out even if it holds files (they are overwritten)");
  return f;
}

void check_md(const PointOptions& p) {
  const bool scanning = p.given("velocity-scan");
  const bool records = !p.list("record").empty();
  if (p.given("out") && !records && !scanning && !sampling(p))
    throw InputError("out", "needs --record or --velocity-scan");
  if (scanning) {
    parse_scan(p.text("velocity-scan"), "velocity-scan");
    if (p.given("velocity")) throw InputError("velocity", "conflicts with --velocity-scan");
    if (records) throw InputError("record", "applies to one run, not to --velocity-scan");
    if (p.flag("compare"))
      throw InputError("compare", "applies to one run, not to --velocity-scan");
  }
  check_thermal(p);
  if (sampling(p) && (scanning || records || p.flag("compare")))
    throw InputError("samples",
                     "runs draws of one setting (no --velocity-scan, --record or --compare)");
  if (p.given("record-dt") && !p.has("record", "trajectory"))
    throw InputError("record-dt", "needs --record trajectory");
  const WallKind wall = from_string<WallKind>(p.text("wall"), "wall");
  const ImpactRule impact = from_string<ImpactRule>(p.text("impact"), "impact");
  if (wall == WallKind::hard && p.given("zeta"))
    throw InputError("zeta", "applies only to --wall soft or well");
  if (wall != WallKind::hard && !p.given("zeta"))
    throw InputError("zeta", "--wall " + p.text("wall") + " needs a stiffness --zeta");
  if (wall == WallKind::well && impact != ImpactRule::automatic)
    throw InputError("impact", "applies only to --wall hard or soft (the well has no crossing)");
  check_chain(p);
}

MdOptions md_options(const PointOptions& p) {
  MdOptions o;
  o.integrator = from_string<Integrator>(p.text("integrator"), "integrator");
  o.wall = from_string<WallKind>(p.text("wall"), "wall");
  o.impact = from_string<ImpactRule>(p.text("impact"), "impact");
  o.zeta = o.wall == WallKind::hard ? 0.0 : p.number("zeta");
  o.velocity = p.number("velocity");
  o.dt = p.number("dt");
  o.duration = p.number("duration");
  o.bond = from_string<BondKind>(p.text("bond"), "bond");
  o.alpha = p.number("alpha");
  o.beta = p.number("beta");
  o.toda_a = p.number("toda-a");
  o.toda_b = p.number("toda-b");
  o.epsilon = p.number("epsilon");
  o.hertz_k = p.number("hertz-k");
  o.thermal = thermal(p);
  o.temperature = p.number("temperature");
  o.seed = p.count("thermal-seed");
  return o;
}

// The bond and the parameters given (0: from the chain's k, md.hpp).
nlohmann::json bond_json(const MdOptions& o) {
  nlohmann::json b = {{"kind", to_string(o.bond)}};
  for (const auto& [key, value] : {std::pair{"alpha", o.alpha},
                                   {"beta", o.beta},
                                   {"toda_a", o.toda_a},
                                   {"toda_b", o.toda_b},
                                   {"epsilon", o.epsilon},
                                   {"hertz_k", o.hertz_k}}) {
    if (value != 0.0) b[key] = value;
  }
  return b;
}

// eta(v) at log-spaced speeds: one CSV row per speed, flushed (a killed scan keeps its rows),
// then the figure; the rows are in the JSON as well.
RunOutcome run_scan(const PointOptions& p, const RunContext& ctx, const Chain& chain,
                    MdOptions options) {
  const Scan scan = parse_scan(p.text("velocity-scan"), "velocity-scan");
  for (const double v : {scan.from, scan.to}) {  // refused before any file is touched
    options.velocity = v;
    try {
      check_md_options(chain, options);
    } catch (const InputError& e) {
      throw InputError(e.field() == "velocity" ? "velocity-scan" : e.field(),
                       e.message() + " (at --velocity-scan v = " + format_number(v) + ")");
    }
  }
  const std::filesystem::path dir = record_directory(p.text("out"), p.flag("force"));
  const std::filesystem::path path = dir / "velocity_scan.csv";
  files::StreamFile file(path, {"out", "CSV file", true, nullptr});
  std::ostream& out = file.out();
  out << ctx.csv_comment;
  out << "velocity[a/"
         "t0],eta,velocity_ratio,collisions,contact_time[t0],energy_drift,steps,dt[t0],"
         "stop_reason\n";
  out.precision(17);
  nlohmann::json rows = nlohmann::json::array();
  StopReason worst = StopReason::receded;
  const Stopwatch clock;
  MdResult r;
  const bool done = scan_values(
      scan, ctx, "velocity scan", "v",
      [&](std::size_t, double v) {
        options.velocity = v;
        r = md(chain, options);
      },
      [&](std::size_t) {
        if (!is_final(r.stop_reason)) worst = r.stop_reason;
        out << options.velocity << ',' << r.eta << ',' << r.velocity_ratio << ',' << r.collisions
            << ',' << r.contact_time << ',' << r.energy_drift << ',' << r.steps << ',' << r.dt
            << ',' << to_string(r.stop_reason) << '\n';
        file.flush();  // a killed scan keeps every finished row; a lost one stops the scan
        rows.push_back({{"velocity", options.velocity},
                        {"eta", r.eta},
                        {"collisions", r.collisions},
                        {"energy_drift", r.energy_drift},
                        {"stop_reason", to_string(r.stop_reason)}});
      });
  if (!done) {
    RunOutcome stopped;
    stopped.stop_reason = StopReason::interrupted;
    stopped.doc = nullptr;
    stopped.what = "the scan";
    return stopped;
  }
  file.close();
  const bool drawn =
      ctx.figure &&
      ctx.figure("plot_beyond.py",
                 {"velocity-scan", path.string(), (dir / "velocity_scan").string(), chain.name,
                  to_string(options.bond), to_string(options.integrator)});
  RunOutcome outcome;
  nlohmann::json doc = metadata(p, chain, scan.from);
  doc["bond"] = bond_json(options);
  doc["integrator"] = to_string(options.integrator);
  doc["wall"] = to_string(options.wall);
  doc["velocity_scan"] = rows;
  doc["csv"] = path.string();
  doc["timing"] = {{"md_s", clock.seconds()}};
  outcome.doc = std::move(doc);
  outcome.summary =
      fmt::format("velocity scan ({} bonds, {}): {} speeds from {} to {}\n",
                  to_string(options.bond), chain.name, scan.count, scan.from, scan.to);
  for (const auto& row : rows)
    outcome.summary +=
        fmt::format("  v = {:<12.6g} eta = {:.12f}  collisions {}  ({})\n",
                    row["velocity"].get<double>(), row["eta"].get<double>(),
                    row["collisions"].get<std::size_t>(), row["stop_reason"].get<std::string>());
  outcome.summary +=
      fmt::format("wrote {}{}\n", path.string(), drawn ? " and velocity_scan.png/.svg/.pdf" : "");
  outcome.figure_failed = !drawn;
  outcome.stop_reason = worst;
  outcome.what = "a run of the scan";
  return outcome;
}

RunOutcome run_md(const PointOptions& p, const RunContext& ctx) {
  check_md(p);
  const Chain chain = build_chain(p);
  const MdOptions options = md_options(p);
  const double velocity = options.velocity;
  if (sampling(p)) {
    nlohmann::json base = metadata(p, chain, velocity);
    base["solver"] = "md";
    base["bond"] = bond_json(options);
    return thermal_samples_outcome(
        p, ctx, chain, chain.total_mass(), velocity, std::move(base), [&](std::uint64_t seed) {
          MdOptions one = options;
          one.seed = seed;
          const MdResult r = md(chain, one);
          return ThermalDraw{r.eta, r.velocity_ratio, r.collisions, r.stop_reason};
        });
  }
  if (p.given("velocity-scan")) return run_scan(p, ctx, chain, options);

  const bool want_traj = p.has("record", "trajectory");
  std::optional<TrajectoryRecorder> trajectory;
  if (want_traj) {
    const double step = options.dt > 0 ? options.dt : default_md_step(chain, options);
    const double record_dt = p.number("record-dt");
    record_dt_as_field(
        [&] { return &trajectory.emplace(chain, record_dt > 0 ? record_dt : 100.0 * step); });
  }
  const std::unique_ptr<Observer> progress = observer_for(ctx, "md", velocity);
  ObserverList observers{progress.get(), trajectory ? &*trajectory : nullptr};

  const Stopwatch clock;
  const MdResult result = record_dt_as_field([&] { return md(chain, options, &observers); });
  const double md_s = clock.seconds();

  std::optional<ExactResult> exact;
  double exact_s = 0;
  if (p.flag("compare")) {
    const Stopwatch exact_clock;
    exact = exact_eta(chain, options.wall, options.zeta, velocity, spectrum_solver_of(p));
    exact_s = exact_clock.seconds();
  }
  if (!p.list("record").empty()) {
    const std::filesystem::path dir = record_directory(p.text("out"), p.flag("force"));
    if (p.has("record", "impacts"))
      write_impacts_csv(dir / "impacts.csv", result.impact_times, result.impact_speeds, chain,
                        velocity, ctx.csv_comment);
    if (want_traj)
      write_trajectory_csv(dir / "trajectory.csv", trajectory->trajectory(), ctx.csv_comment);
  }

  const char* rule = options.wall == WallKind::well ? "none" : to_string(result.impact_rule);
  RunOutcome out;
  nlohmann::json doc = to_json(result);
  doc.update(metadata(p, chain, velocity));
  doc["integrator"] = to_string(options.integrator);
  doc["bond"] = bond_json(options);
  doc.update(thermal_json(p));
  doc["wall"] = to_string(options.wall);
  doc["zeta"] = options.zeta;
  doc["impact_rule"] = rule;
  doc["timing"] = {{"md_s", md_s},
                   {"ns_per_particle_step", md_s * 1e9 / static_cast<double>(result.steps) /
                                                static_cast<double>(result.n)}};
  if (exact) {
    doc["eta_exact"] = exact->eta;
    doc["eta_difference"] = result.eta - exact->eta;
    doc["collisions_exact"] = exact->collisions;
    doc["stop_reason_exact"] = to_string(exact->stop_reason);
    doc["exact_model"] = exact->model;
    doc["timing"]["exact_s"] = exact_s;
  }
  out.doc = std::move(doc);
  out.summary =
      fmt::format("md ({}, {} bonds, {} wall{}, impact rule {}): {}\n",
                  to_string(options.integrator), to_string(options.bond), to_string(options.wall),
                  options.wall == WallKind::hard ? "" : fmt::format(", zeta = {}", options.zeta),
                  rule, chain.name) +
      summary_text(result);
  if (exact) {
    out.summary += fmt::format(
        "  eta_exact                    {:.15g}   {} (difference {:.3e}; {})\n", exact->eta,
        exact->model, result.eta - exact->eta, to_string(exact->stop_reason));
  }
  out.summary += fmt::format("  time: md {:.3f} s{}\n", md_s,
                             exact ? fmt::format(", exact {:.3f} s", exact_s) : "");
  out.stop_reason = result.stop_reason;
  // Both answers must be final: a comparison with an unfinished exact run is no comparison.
  if (exact && !is_final(exact->stop_reason) && is_final(result.stop_reason)) {
    out.stop_reason = exact->stop_reason;
    out.what = "the exact solver (--compare)";
  }
  return out;
}

}  // namespace

Solver md_solver() {
  Solver s;
  s.name = "md";
  s.summary = "molecular dynamics of the chain: integrators, walls and bonds";
  s.docs = OptionGroup::md;
  s.description =
      "Molecular dynamics of the chain in particle coordinates (paper Sec. II, last paragraph):\n"
      "Euler-Cromer or velocity Verlet, against a hard wall, a one-sided soft wall (force\n"
      "-zeta x_1 while x_1 < 0) or a harmonic well (zeta x_1^2 / 2). Same initial state as\n"
      "`hard`. The run ends when the state proves no further contact (hard, soft), or after\n"
      "--duration (well). Nonlinear bonds (--bond) beyond the paper: conventions.md.";
  s.footer =
      "Examples:\n"
      "  restitution md --n 100 --integrator euler-cromer --compare     the paper's check\n"
      "  restitution md --preset cushioned --n 33 --wall soft --zeta 50 --json\n"
      "  restitution md --n 20 --bond fpu-beta --beta 1 --velocity-scan 0.01:3:13 --out scan\n"
      "Units: m = a = v_c = 1; times in t0 (= a/v_c at the default --velocity 1). Exit codes as\n"
      "for `hard`.";
  s.sweeps = true;
  s.checkpoints = false;
  s.fields = md_fields();
  s.check = check_md;
  s.run = run_md;
  return s;
}

}  // namespace restitution::run

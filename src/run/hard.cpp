// The `hard` solver's point: a chain hitting a hard wall (hard_wall.hpp), cold or thermal,
// with its records, checkpoints and the extended-precision digits check.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include "chain_fields.hpp"
#include "hard_records.hpp"
#include "restitution/checkpoint.hpp"
#include "restitution/errors.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/io.hpp"
#include "restitution/recorders.hpp"
#include "restitution/thermal.hpp"
#include "restitution/threads.hpp"
#include "restitution/version.hpp"
#include "run_support.hpp"
#include "solvers.hpp"

namespace restitution::run {
namespace {

// "1,2,5" or "all" -> 0-based mode indices; default: all for n <= 64, else 1..10.
std::vector<std::size_t> parse_modes(const std::string& text, std::size_t n) {
  std::vector<std::size_t> modes;
  if (text.empty() || text == "all") {
    const std::size_t count = text.empty() && n > 64 ? 10 : n;
    for (std::size_t j = 0; j < count; ++j) modes.push_back(j);
    return modes;
  }
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    long long j = 0;
    try {
      j = std::stoll(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || j < 1 || static_cast<std::size_t>(j) > n) {
      throw InputError("modes", "expected mode numbers 1.." + std::to_string(n) +
                                    " separated by commas (1 = c.m. mode), got '" + item + "'");
    }
    modes.push_back(static_cast<std::size_t>(j - 1));
  }
  return modes;
}

std::vector<PointField> hard_fields() {
  std::vector<PointField> f = chain_fields();
  PointField velocity;
  velocity.name = "velocity";
  velocity.fallback = 1.0;
  velocity.lo = 0;
  velocity.lo_closed = false;
  PointField max_impacts;
  max_impacts.name = "max-impacts";
  max_impacts.type = FieldType::count;
  max_impacts.fallback = 0;
  max_impacts.lo = 1;  // (0, the default, is "automatic"; a given value is at least 1)
  max_impacts.hi = 1.9e19;
  PointField precision;
  precision.name = "precision";
  precision.type = FieldType::text;
  precision.fallback = "double";
  precision.choices = enum_names<Precision>();
  PointField engine = precision;
  engine.name = "engine";
  engine.fallback = "auto";
  engine.choices = enum_names<HardWallEngine>();
  PointField reference;
  reference.name = "reference";
  reference.type = FieldType::flag;
  reference.fallback = false;
  PointField digits = reference;
  digits.name = "check-digits";
  for (PointField* x : {&velocity, &max_impacts, &precision, &engine, &reference, &digits})
    f.push_back(*x);
  for (PointField& t : thermal_fields()) f.push_back(t);
  f.push_back(run_field("record", FieldType::list, nlohmann::json::array(),
                        {"impacts", "modes", "trajectory"}));
  f.push_back(run_field("out", FieldType::text, "out"));
  f.push_back(run_field("force", FieldType::flag, false));
  f.push_back(run_field("modes", FieldType::text, nullptr));
  f.push_back(run_field("record-dt", FieldType::number, 0.0));
  f.push_back(run_field("checkpoint", FieldType::text, nullptr));
  f.push_back(run_field("checkpoint-every", FieldType::number, 60.0));
  f.push_back(run_field("resume", FieldType::text, nullptr));
  f.back().file = true;
  describe(f, "out", "Directory for --record files (default out/)");
  describe(f, "force",
           "Write into --out even if it holds files (they are overwritten); let --checkpoint "
           "replace a file that is not a checkpoint");
  return f;
}

void check_hard(const PointOptions& p) {
  const bool want_modes = p.has("record", "modes"), want_traj = p.has("record", "trajectory");
  const bool records = !p.list("record").empty();
  check_thermal(p);
  if (thermal(p)) {
    // The thermal runs are on the event-driven kernel (thermal.hpp): impacts only.
    for (const char* name : {"precision", "reference", "check-digits", "engine", "checkpoint",
                             "checkpoint-every", "resume", "modes", "record-dt"}) {
      if (p.given(name)) throw InputError(name, "is not available with --initial thermal");
    }
    if (want_modes || want_traj)
      throw InputError("record", "--initial thermal records impacts only");
    if (sampling(p) && records)
      throw InputError("record", "applies to one draw, not to --samples (use --out alone)");
    if (p.given("out") && !records && !sampling(p))
      throw InputError("out", "needs --record (or --samples)");
    check_chain(p);
    return;
  }
  const Precision precision = from_string<Precision>(p.text("precision"), "precision");
  if (p.given("out") && !records) throw InputError("out", "needs --record");
  if (p.given("modes") && !want_modes) throw InputError("modes", "needs --record modes");
  if (p.given("record-dt") && !want_traj)
    throw InputError("record-dt", "needs --record trajectory");
  if (from_string<HardWallEngine>(p.text("engine"), "engine") == HardWallEngine::convolution) {
    if (precision == Precision::extended)
      throw InputError("engine", "convolution runs in double precision (drop --precision)");
    if (p.flag("reference"))
      throw InputError("engine", "convolution has no reference search (drop --reference)");
    if (want_traj) throw InputError("record", "trajectory needs the modes engine (--engine modes)");
    if (p.given("modes"))
      throw InputError("modes",
                       "per-impact mode energies need the modes engine; convolution records "
                       "the final modes only");
  }
  if (precision == Precision::extended && (want_modes || want_traj))
    throw InputError("precision", "extended runs record impacts only (not modes or trajectory)");
  if (p.flag("check-digits") && precision == Precision::extended)
    throw InputError("check-digits", "is a second run in extended precision: drop --precision");
  if (p.flag("check-digits") && p.given("resume"))
    throw InputError("check-digits", "cannot be combined with --resume");
  if (p.given("checkpoint-every") && !p.given("checkpoint") && !p.given("resume"))
    throw InputError("checkpoint-every", "needs --checkpoint or --resume");
  if ((p.given("checkpoint") || p.given("resume")) && (want_modes || want_traj))
    throw InputError("record",
                     "with a checkpoint, records impacts only (not modes or "
                     "trajectory: they would miss the part before a resume)");
  if (p.given("resume")) {
    // The run's inputs come from the file.
    for (const char* name :
         {"preset", "n", "k", "ratio", "seed", "spread", "mass-spread", "chain", "solver",
          "velocity", "precision", "reference", "engine", "max-impacts"}) {
      // (A bare "chain" names the chain as a whole, not its file.)
      if (p.given(name))
        throw InputError(name == std::string("chain") ? "--chain" : name,
                         "comes from the checkpoint with --resume");
    }
  } else {
    check_chain(p);
  }
  // The file the run will write checkpoints to (checkpoint, or the resume file it continues),
  // refused now rather than at the run's first checkpoint: never the chain file, a FIFO or
  // another kind's file (without force), nor one another run is writing.
  if (p.given("checkpoint")) {
    check_checkpoint_target(p.text("checkpoint"), p.flag("force"), {p.text("chain")});
  } else if (p.given("resume")) {
    check_checkpoint_free(p.text("resume"));  // (whether it is a checkpoint, reading it tells)
  }
}

struct Report {  // what the output says about the run besides its result
  const Chain& chain;
  double velocity;
  std::string spectrum_solver, precision;
  bool reference;
  double spectrum_s, dynamics_s;
  HardWallEngine engine;            // the engine that ran (auto resolved)
  nlohmann::json digits = nullptr;  // check-digits
  nlohmann::json params = nullptr;  // resume: the resumed run's options, over the point's
};

// check-digits: the same run in long double on the reference search, and the digits of eta the
// two share, -log10 |eta - eta_extended| / eta (17 when they are equal).
nlohmann::json digits_check(const Chain& chain, const Spectrum& spectrum, HardWallOptions options,
                            const HardWallResult& standard, const RunContext& ctx) {
  options.precision = Precision::extended;
  options.reference = true;
  options.engine = HardWallEngine::modes;
  options.checkpoint.clear();
  const std::unique_ptr<Observer> progress =
      observer_for(ctx, "hard wall, extended precision check", options.velocity);
  const HardWallResult extended =
      record_dt_as_field([&] { return hard_wall(chain, spectrum, options, progress.get()); });
  const double difference = std::abs(standard.eta - extended.eta);
  const double digits =
      difference > 0 ? std::min(17.0, -std::log10(difference / std::abs(extended.eta))) : 17.0;
  return {{"eta_extended", extended.eta},
          {"collisions_extended", extended.collisions},
          {"difference", difference},
          {"digits", digits},
          {"stop_reason_extended", to_string(extended.stop_reason)}};
}

// The record policy: which files --record names, in --out.
void write_records(const PointOptions& p, const RunContext& ctx, const HardWallResult& result,
                   const Chain& chain, double velocity, const ModeEnergyRecorder* mode_energies,
                   const FinalModeRecorder* final_modes, const Spectrum* spectrum,
                   const Trajectory* trajectory) {
  if (p.list("record").empty()) return;
  const std::filesystem::path dir = record_directory(p.text("out"), p.flag("force"));
  if (p.has("record", "impacts")) {
    write_impacts_csv(dir / "impacts.csv", result.impact_times, result.impact_speeds, chain,
                      velocity, ctx.csv_comment);
  }
  if (mode_energies)
    write_mode_energies_csv(dir / "mode_energies.csv", *mode_energies, ctx.csv_comment);
  if (final_modes)
    write_final_modes_csv(dir / "final_modes.csv", *final_modes, *spectrum, ctx.csv_comment);
  if (trajectory) write_trajectory_csv(dir / "trajectory.csv", *trajectory, ctx.csv_comment);
}

RunOutcome outcome(const PointOptions& p, const HardWallResult& result, const Report& r) {
  const double impacts = static_cast<double>(result.collisions);
  RunOutcome out;
  out.stop_reason = result.stop_reason;
  nlohmann::json doc = to_json(result);
  doc.update(metadata(p, r.chain, r.velocity));
  if (!r.params.is_null()) doc["params"].update(r.params);
  doc["spectrum_solver"] = r.spectrum_solver;
  doc["precision"] = r.precision;
  doc["search"] = r.reference ? "reference" : "fast";
  doc["engine"] = to_string(r.engine);
  doc["threads"] = max_threads();
  doc["threads_used"] = threads_used();
  if (!r.digits.is_null()) doc["check_digits"] = r.digits;
  doc["timing"] = {
      {"spectrum_s", r.spectrum_s},
      {"dynamics_s", r.dynamics_s},
      {"ns_per_impact_mode", r.dynamics_s * 1e9 / (impacts * static_cast<double>(r.chain.size()))},
      {"passes_per_impact", static_cast<double>(result.passes) / impacts}};
  out.doc = std::move(doc);
  out.summary = fmt::format("hard wall: {}\n", r.chain.name) + summary_text(result) +
                fmt::format("  time: spectrum ({}) {:.3f} s, dynamics {:.3f} s\n",
                            r.spectrum_solver, r.spectrum_s, r.dynamics_s);
  if (!r.digits.is_null()) {
    out.summary += fmt::format(
        "  check_digits: extended precision eta = {:.17g} (f = {}); the two share "
        "{:.1f} digits of eta\n",
        r.digits["eta_extended"].get<double>(), r.digits["collisions_extended"].get<std::size_t>(),
        r.digits["digits"].get<double>());
  }
  return out;
}

// initial thermal: one draw (the usual result and records), or samples draws.
RunOutcome run_thermal(const PointOptions& p, const RunContext& ctx, const Chain& chain) {
  const Stopwatch clock;
  const double velocity = p.number("velocity");
  const double temperature = p.number("temperature");
  const Spectrum spectrum = restitution::spectrum(chain, spectrum_solver_of(p));
  const double spectrum_s = clock.seconds();
  if (sampling(p)) {
    return thermal_samples_outcome(
        p, ctx, chain, chain.total_mass(), velocity,
        [&] {
          nlohmann::json base = metadata(p, chain, velocity);
          base["solver"] = "hard";
          return base;
        }(),
        [&](std::uint64_t seed) {
          const HardWallResult r = hard_wall_thermal(chain, spectrum, velocity, temperature, seed);
          return ThermalDraw{r.eta, r.velocity_ratio, r.collisions, r.stop_reason};
        });
  }
  const std::unique_ptr<Observer> progress = observer_for(ctx, "hard wall (thermal)", velocity);
  const HardWallResult result = hard_wall_thermal(chain, spectrum, velocity, temperature,
                                                  p.count("thermal-seed"), progress.get());
  write_records(p, ctx, result, chain, velocity, nullptr, nullptr, nullptr, nullptr);
  RunOutcome out;
  out.stop_reason = result.stop_reason;
  nlohmann::json doc = to_json(result);
  doc.update(metadata(p, chain, velocity));
  doc.update(thermal_json(p));
  doc["spectrum_solver"] = spectrum.solver;
  doc["engine"] = "event-driven (thermal)";
  doc["timing"] = {{"spectrum_s", spectrum_s}, {"dynamics_s", clock.seconds() - spectrum_s}};
  out.doc = std::move(doc);
  out.summary = fmt::format("hard wall, thermal (T = {}, seed {}): {}\n", temperature,
                            p.count("thermal-seed"), chain.name) +
                summary_text(result) + fmt::format("  time: {:.3f} s\n", clock.seconds());
  return out;
}

// resume FILE: the checkpoint's run, continued; its inputs come from the file.
RunOutcome run_resumed(const PointOptions& p, const RunContext& ctx) {
  const std::string& resume = p.text("resume");
  const CheckpointInfo info = read_checkpoint(resume);
  if (info.solver != "hard")
    throw InputError("resume", resume + " is a checkpoint of `" + info.solver + "`");
  if (ctx.notes && (info.isa != instruction_set() || info.version != std::string(version))) {
    std::fprintf(stderr,
                 "warning: %s was written by restitution %s (isa: %s); this is %s (isa: "
                 "%s): the result may differ from the uninterrupted run in the last bits\n",
                 resume.c_str(), info.version.c_str(), info.isa.c_str(), version,
                 instruction_set());
  }
  const Stopwatch clock;
  const std::unique_ptr<Observer> progress =
      observer_for(ctx, "hard wall (resumed)", info.velocity);
  const HardWallResult result = resume_hard_wall(
      resume, p.text("checkpoint"),
      p.given("checkpoint-every") ? p.number("checkpoint-every") : 0.0, progress.get());
  write_records(p, ctx, result, info.chain, info.velocity, nullptr, nullptr, nullptr, nullptr);
  Report report{info.chain,     info.velocity, info.spectrum_solver, to_string(info.precision),
                info.reference, 0.0,           clock.seconds(),      info.engine};
  report.params = resumed_params(info);
  report.params["precision"] = to_string(info.precision);
  report.params["reference"] = info.reference;
  report.params["engine"] = to_string(info.engine);
  return outcome(p, result, report);
}

RunOutcome run_hard(const PointOptions& p, const RunContext& ctx) {
  check_hard(p);
  // Held from here on, before the spectrum: a second run on the same file refuses at once.
  std::optional<CheckpointLock> lock;
  if (p.given("checkpoint") || p.given("resume"))
    lock.emplace(p.given("checkpoint") ? p.text("checkpoint") : p.text("resume"));
  if (p.flag("force") && p.given("checkpoint"))
    allow_replacing_checkpoint_target(p.text("checkpoint"));
  if (p.given("resume")) return run_resumed(p, ctx);
  const bool want_modes = p.has("record", "modes"), want_traj = p.has("record", "trajectory");
  const double velocity = p.number("velocity");
  HardWallOptions options;
  options.velocity = velocity;
  options.max_impacts = p.size("max-impacts");
  options.precision = from_string<Precision>(p.text("precision"), "precision");
  options.engine = from_string<HardWallEngine>(p.text("engine"), "engine");
  // Extended precision checks the digits of the double result on the reference search.
  options.reference = p.flag("reference") || options.precision == Precision::extended;
  options.checkpoint = p.text("checkpoint");
  options.checkpoint_every = p.number("checkpoint-every");

  const Chain chain = build_chain(p);
  if (thermal(p)) return run_thermal(p, ctx, chain);
  announce_large_run(chain.size(), options.precision == Precision::extended,
                     chosen_engine(chain, options) == HardWallEngine::convolution, ctx.notes);
  if (spectrum_solver_of(p) == SpectrumSolver::closed_form && !chain.homogeneous())
    throw InputError("solver", "closed-form needs a homogeneous chain (equal masses and springs)");
  check_hard_wall_records(chain, options, want_modes, want_traj);
  const Stopwatch clock;
  const Spectrum spectrum =
      restitution::spectrum(chain, spectrum_solver_of(p),
                            ctx.spectrum_progress ? ctx.spectrum_progress() : SpectrumProgress{});
  const double spectrum_s = clock.seconds();

  HardWallRecords records =
      hard_wall_records(chain, spectrum, options, want_modes, want_traj,
                        want_modes && p.given("modes") ? parse_modes(p.text("modes"), chain.size())
                                                       : std::vector<std::size_t>{},
                        p.number("record-dt"));
  const std::unique_ptr<Observer> progress = observer_for(ctx, "hard wall", velocity);
  ObserverList observers = records.observers(progress.get());
  const HardWallResult result =
      record_dt_as_field([&] { return hard_wall(chain, spectrum, options, &observers); });
  const double dynamics_s = clock.seconds() - spectrum_s;

  Report report{chain,
                velocity,
                spectrum.solver,
                p.text("precision"),
                options.reference,
                spectrum_s,
                dynamics_s,
                chosen_engine(chain, options)};
  if (p.flag("check-digits")) report.digits = digits_check(chain, spectrum, options, result, ctx);
  write_records(p, ctx, result, chain, velocity,
                records.mode_energies ? &*records.mode_energies : nullptr,
                records.final_modes ? &*records.final_modes : nullptr, &spectrum,
                records.trajectory ? &records.trajectory->trajectory() : nullptr);
  return outcome(p, result, report);
}

}  // namespace

Solver hard_solver() {
  Solver s;
  s.name = "hard";
  s.summary = "a chain hitting a hard wall, exact normal-mode dynamics";
  s.docs = OptionGroup::hard;
  s.description =
      "A chain hitting a hard wall at x = 0, solved exactly by the normal-mode mapping\n"
      "(paper Eqs. 8-13). Initial state: unstrained, every particle at -v_c, particle 1 at the\n"
      "wall at t = 0. Prints eta = K_a/K_b (translational kinetic energy after/before) and the\n"
      "per-impact story; the run ends when a bound proves no further impact is possible.";
  s.footer =
      "Examples:\n"
      "  restitution hard --n 9 --k 8                         the paper's Fig. 2-4 chain\n"
      "  restitution hard --preset cushioned --n 33 --ratio 0.2 --json\n"
      "  restitution hard --chain chain.json --record impacts,modes --out out/run1\n"
      "Units: m = a = v_c = 1; times in t0 (= a/v_c at the default --velocity 1), energies in\n"
      "m a^2/t0^2.\n"
      "Exit codes: 0 done (end proved), 2 bad input (one line on stderr), 3 stopped before the\n"
      "end was proved (--max-impacts), 1 internal error.";
  s.sweeps = true;
  s.checkpoints = true;
  s.fields = hard_fields();
  s.check = check_hard;
  s.run = run_hard;
  return s;
}

}  // namespace restitution::run

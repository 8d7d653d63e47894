// The `soft` solver's point: a chain hitting a soft wall, exactly (soft_wall.hpp): the one-sided
// wall (with checkpoints) or the harmonic well, beside the perturbation theory of paper Sec. V
// (perturbation.hpp); cold or thermal; one zeta or a scan of them (zeta_scan.csv).
#include <fmt/core.h>

#include <cmath>
#include <optional>
#include <ostream>

#include "chain_fields.hpp"
#include "restitution/checkpoint.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/io.hpp"
#include "restitution/perturbation.hpp"
#include "restitution/schema.hpp"
#include "restitution/soft_wall.hpp"
#include "run_support.hpp"
#include "scan.hpp"
#include "solvers.hpp"

namespace restitution::run {
namespace {

struct Row {  // everything one zeta gives
  double zeta = 0;
  SoftWallResult one_sided;
  WellResult well;
  PerturbativeResult theory;
};

std::vector<PointField> soft_fields() {
  std::vector<PointField> f = chain_fields();
  PointField zeta;
  zeta.name = "zeta";
  zeta.fallback = 0.0;  // (none: a run needs zeta, a scan refuses it)
  zeta.lo = 0;
  zeta.lo_closed = false;
  PointField model;
  model.name = "model";
  model.type = FieldType::text;
  model.fallback = "one-sided";
  model.choices = enum_names<SoftModel>();
  PointField velocity = zeta;
  velocity.name = "velocity";
  velocity.fallback = 1.0;
  PointField max_impacts;
  max_impacts.name = "max-impacts";
  max_impacts.type = FieldType::count;
  max_impacts.fallback = 0;
  max_impacts.lo = 1;  // (0, the default, is "automatic"; a given value is at least 1)
  max_impacts.hi = 1.9e19;
  for (PointField* x : {&zeta, &model, &velocity, &max_impacts}) f.push_back(*x);
  for (PointField& t : thermal_fields()) f.push_back(t);
  f.push_back(run_field("checkpoint", FieldType::text, nullptr));
  f.push_back(run_field("checkpoint-every", FieldType::number, 60.0));
  f.push_back(run_field("resume", FieldType::text, nullptr));
  f.push_back(run_field("zeta-scan", FieldType::text, nullptr));
  f.push_back(run_field("out", FieldType::text, nullptr));
  f.push_back(run_field("force", FieldType::flag, false));
  field_named(f, "resume").file = true;
  field_named(f, "zeta-scan").writes_stdout = true;  // (without --out)
  for (const char* name : {"checkpoint", "checkpoint-every", "resume"})
    describe(f, name, option_help(OptionGroup::hard, name));
  describe(f, "zeta-scan",
           "FROM:TO:COUNT: eta(zeta) at COUNT log-spaced zeta, as CSV (both models, Eq. 20, "
           "Eq. 21) on stdout or into --out/zeta_scan.csv");
  describe(f, "out", "Directory for zeta_scan.csv (with --zeta-scan)");
  describe(f, "force",
           "Write into --out even if it holds files (they are overwritten); let --checkpoint "
           "replace a file that is not a checkpoint");
  return f;
}

bool well(const PointOptions& p) {
  return from_string<SoftModel>(p.text("model"), "model") == SoftModel::well;
}

void check_soft(const PointOptions& p) {
  const bool scanning = p.given("zeta-scan");
  if (p.given("checkpoint-every") && !p.given("checkpoint") && !p.given("resume"))
    throw InputError("checkpoint-every", "needs --checkpoint or --resume");
  if ((p.given("checkpoint") || p.given("resume")) && (scanning || well(p)))
    throw InputError(p.given("checkpoint") ? "checkpoint" : "resume",
                     "applies to one one-sided run (the well and the scan are closed forms)");
  if (p.given("resume")) {
    // The run's inputs come from the file.
    for (const char* name : {"preset", "n", "k", "ratio", "seed", "spread", "mass-spread", "chain",
                             "solver", "velocity", "zeta", "max-impacts"}) {
      // (A bare "chain" names the chain as a whole, not its file.)
      if (p.given(name))
        throw InputError(name == std::string("chain") ? "--chain" : name,
                         "comes from the checkpoint with --resume");
    }
    check_checkpoint_free(p.text("resume"));  // (whether it is a checkpoint, reading it tells)
    return;
  }
  check_thermal(p);
  if (thermal(p)) {
    for (const char* name : {"zeta-scan", "checkpoint", "checkpoint-every"}) {
      if (p.given(name)) throw InputError(name, "is not available with --initial thermal");
    }
    if (well(p)) throw InputError("model", "--initial thermal runs the one-sided wall");
    if (p.given("out") && !sampling(p)) throw InputError("out", "needs --samples (or --zeta-scan)");
  }
  if (scanning && p.given("zeta")) throw InputError("zeta", "conflicts with --zeta-scan");
  if (!scanning && !p.given("zeta")) throw InputError("zeta", "is required (or --zeta-scan)");
  if (p.given("out") && !scanning && !sampling(p)) throw InputError("out", "needs --zeta-scan");
  if (scanning) parse_scan(p.text("zeta-scan"), "zeta-scan");
  check_chain(p);
  // As `hard`'s: the checkpoint's file refused before the run rather than at its first write.
  if (p.given("checkpoint"))
    check_checkpoint_target(p.text("checkpoint"), p.flag("force"), {p.text("chain")});
}

// One zeta: the one-sided wall and the well as asked, and the perturbation theory.
Row solve(const PointOptions& p, const RunContext& ctx, const Chain& chain, const Spectrum& free,
          double zeta, bool one_sided, bool harmonic) {
  Row row;
  row.zeta = zeta;
  if (one_sided) {
    SoftWallOptions o;
    o.zeta = zeta;
    o.velocity = p.number("velocity");
    o.max_impacts = p.size("max-impacts");
    o.checkpoint = p.text("checkpoint");
    o.checkpoint_every = p.number("checkpoint-every");
    const std::unique_ptr<Observer> progress = observer_for(ctx, "soft wall", o.velocity);
    row.one_sided = soft_wall(chain, free, o, progress.get());
  }
  if (harmonic) row.well = harmonic_well(chain, free, zeta);
  row.theory = perturbation_theory(chain, free, zeta);
  return row;
}

struct Report {  // what the output says about the run besides its row
  const Chain& chain;
  double velocity;
  std::string spectrum_solver;
  bool well;
  double seconds;
  nlohmann::json thermal = nullptr;  // initial thermal: its keys
  nlohmann::json params = nullptr;   // resume: the resumed run's options, over the point's
};

RunOutcome outcome(const PointOptions& p, const Row& row, const Report& r) {
  RunOutcome out;
  out.stop_reason = r.well ? row.well.stop_reason : row.one_sided.stop_reason;
  nlohmann::json doc = r.well ? to_json(row.well) : to_json(row.one_sided);
  doc.update(to_json(row.theory));
  doc.update(metadata(p, r.chain, r.velocity));
  if (!r.params.is_null()) doc["params"].update(r.params);
  doc["model"] = p.text("model");
  doc["zeta"] = row.zeta;
  doc["spectrum_solver"] = r.spectrum_solver;
  if (!r.thermal.is_null()) doc.update(r.thermal);
  doc["timing"] = {{"solve_s", r.seconds}};
  out.doc = std::move(doc);
  out.summary =
      fmt::format("soft wall ({}, zeta = {}): {}\n", p.text("model"), row.zeta, r.chain.name) +
      (r.well ? summary_text(row.well) : summary_text(row.one_sided)) + summary_text(row.theory) +
      fmt::format("  time: {:.3f} s\n", r.seconds);
  return out;
}

// initial thermal: one draw of the one-sided wall, or samples draws.
RunOutcome run_thermal(const PointOptions& p, const RunContext& ctx, const Chain& chain,
                       const Spectrum& free) {
  const double zeta = p.number("zeta"), velocity = p.number("velocity");
  const double temperature = p.number("temperature");
  if (sampling(p)) {
    nlohmann::json base = metadata(p, chain, velocity);
    base.update({{"solver", "soft"}, {"zeta", zeta}, {"model", "one-sided"}});
    return thermal_samples_outcome(
        p, ctx, chain, chain.total_mass(), velocity, std::move(base), [&](std::uint64_t seed) {
          const SoftWallResult r =
              soft_wall_thermal(chain, free, zeta, velocity, temperature, seed);
          return ThermalDraw{r.eta, r.velocity_ratio, r.collisions, r.stop_reason};
        });
  }
  const Stopwatch clock;
  const std::unique_ptr<Observer> progress = observer_for(ctx, "soft wall (thermal)", velocity);
  Row row;
  row.zeta = zeta;
  row.one_sided = soft_wall_thermal(chain, free, zeta, velocity, temperature,
                                    p.count("thermal-seed"), progress.get());
  row.theory = perturbation_theory(chain, free, zeta);
  Report report{chain, velocity, free.solver, false, clock.seconds()};
  report.thermal = thermal_json(p);
  return outcome(p, row, report);
}

// resume FILE: the checkpoint's one-sided run, continued; its inputs come from the file.
RunOutcome run_resumed(const PointOptions& p, const RunContext& ctx) {
  const std::string& resume = p.text("resume");
  const CheckpointInfo info = read_checkpoint(resume);
  if (info.solver != "soft")
    throw InputError("resume", resume + " is a checkpoint of `" + info.solver + "`");
  const Stopwatch clock;
  const std::unique_ptr<Observer> progress =
      observer_for(ctx, "soft wall (resumed)", info.velocity);
  Row row;
  row.zeta = info.zeta;
  row.one_sided = resume_soft_wall(resume, p.text("checkpoint"),
                                   p.given("checkpoint-every") ? p.number("checkpoint-every") : 0.0,
                                   progress.get());
  row.theory = perturbation_theory(info.chain, spectrum(info.chain), info.zeta);
  Report report{info.chain, info.velocity, info.spectrum_solver, false, clock.seconds()};
  report.params = resumed_params(info);
  report.params["zeta"] = info.zeta;
  report.params["model"] = to_string(SoftModel::one_sided);
  return outcome(p, row, report);
}

// zeta-scan: one CSV row per zeta (both models, Eq. 20, Eq. 21), into out/zeta_scan.csv or
// ctx's stream, each flushed as it is written. The result is the CSV: no JSON document.
RunOutcome run_scan(const PointOptions& p, const RunContext& ctx, const Chain& chain,
                    const Spectrum& free) {
  const Scan scan = parse_scan(p.text("zeta-scan"), "zeta-scan");
  for (const double zeta : {scan.from, scan.to}) {  // refused before any file is touched
    try {
      check_wall_stiffness(chain, zeta);
    } catch (const InputError& e) {
      throw InputError("zeta-scan", e.message());
    }
  }
  std::optional<files::StreamFile> file;
  if (p.given("out")) {
    file.emplace(record_directory(p.text("out"), p.flag("force")) / "zeta_scan.csv",
                 files::OutputRule{"out", "CSV file", true, nullptr});
  } else if (ctx.stream == nullptr) {
    throw InputError("out", "is needed for the scan's rows (this front end has no stream)");
  }
  std::ostream& out = file ? file->out() : *ctx.stream;
  if (file) out << ctx.csv_comment;
  out << "zeta[m/t0^2],eta_one_sided,inelasticity_one_sided,collisions,contact_time[t0],eta_well,"
         "inelasticity_well,inelasticity_eq20,inelasticity_eq21\n";
  out.precision(17);
  bool all_proved = true;
  Row row;
  const bool done = scan_values(
      scan, ctx, "zeta scan", "zeta",
      [&](std::size_t, double zeta) { row = solve(p, ctx, chain, free, zeta, true, true); },
      [&](std::size_t) {
        all_proved = all_proved && is_final(row.one_sided.stop_reason);
        out << row.zeta << ',' << row.one_sided.eta << ',' << row.one_sided.inelasticity << ','
            << row.one_sided.collisions << ',' << row.one_sided.contact_time << ',' << row.well.eta
            << ',' << row.well.inelasticity << ',' << row.theory.inelasticity_perturbative << ',';
        if (std::isnan(row.theory.inelasticity_asymptotic)) {
          out << "nan";
        } else {
          out << row.theory.inelasticity_asymptotic;
        }
        out << '\n';
        // A killed scan keeps every finished row; a row that cannot be written stops the scan.
        if (file) {
          file->flush();
        } else if (!out.flush()) {
          throw files::OutputError("stdout", "cannot write the scan's rows");
        }
      });
  RunOutcome outcome;
  outcome.doc = nullptr;
  if (!done) {
    outcome.stop_reason = StopReason::interrupted;
    outcome.what = "the scan";
    return outcome;
  }
  if (file) file->close();
  outcome.stop_reason = all_proved ? StopReason::receded : StopReason::horizon;
  return outcome;
}

RunOutcome run_soft(const PointOptions& p, const RunContext& ctx) {
  check_soft(p);
  // Held from here on, before the spectrum: a second run on the same file refuses at once.
  std::optional<CheckpointLock> lock;
  if (p.given("checkpoint") || p.given("resume"))
    lock.emplace(p.given("checkpoint") ? p.text("checkpoint") : p.text("resume"));
  if (p.flag("force") && p.given("checkpoint"))
    allow_replacing_checkpoint_target(p.text("checkpoint"));
  if (p.given("resume")) return run_resumed(p, ctx);
  const Chain chain = build_chain(p);
  const Spectrum free =
      restitution::spectrum(chain, spectrum_solver_of(p),
                            ctx.spectrum_progress ? ctx.spectrum_progress() : SpectrumProgress{});
  if (thermal(p)) return run_thermal(p, ctx, chain, free);
  if (p.given("zeta-scan")) return run_scan(p, ctx, chain, free);
  const bool harmonic = well(p);
  const Stopwatch clock;
  const Row row = solve(p, ctx, chain, free, p.number("zeta"), !harmonic, harmonic);
  return outcome(p, row,
                 Report{chain, p.number("velocity"), free.solver, harmonic, clock.seconds()});
}

}  // namespace

Solver soft_solver() {
  Solver s;
  s.name = "soft";
  s.summary = "a chain hitting a soft wall, exactly, beside the perturbation theory";
  s.docs = OptionGroup::soft;
  s.description =
      "A chain hitting a soft wall, solved exactly, beside the paper's perturbation theory\n"
      "(Sec. V). Models: one-sided (force -zeta x_1 while x_1 < 0, the physical wall; exact\n"
      "piecewise normal modes) or well (H_I = zeta x_1^2 / 2 on both sides, the paper's model;\n"
      "eta after half a period of the lowest mode). Also prints Eq. 20 (any chain) and Eq. 21\n"
      "(homogeneous chains) as eta_perturbative and eta_asymptotic.";
  s.footer =
      "Examples:\n"
      "  restitution soft --n 100 --zeta 1e-4 --json\n"
      "  restitution soft --preset cushioned --n 33 --zeta 5 --model well\n"
      "  restitution soft --n 50 --zeta-scan 1e-6:1e4:41 --out out/scan   (zeta_scan.csv)\n"
      "Units: zeta in m/t0^2 (springs k in the same units). Exit codes as for `hard`.";
  s.sweeps = true;
  s.checkpoints = true;
  s.fields = soft_fields();
  s.check = check_soft;
  s.run = run_soft;
  return s;
}

}  // namespace restitution::run

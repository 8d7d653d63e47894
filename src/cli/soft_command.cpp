// `restitution soft`: a soft wall, exactly (soft_wall.hpp), beside the perturbation theory of
// paper Sec. V (perturbation.hpp).
#include <fmt/core.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "chain_options.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "provenance.hpp"
#include "restitution/checkpoint.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/io.hpp"
#include "restitution/perturbation.hpp"
#include "restitution/schema.hpp"
#include "restitution/soft_wall.hpp"
#include "scan.hpp"
#include "thermal_options.hpp"

namespace restitution::cli {
namespace {

struct Row {  // everything one zeta gives
  double zeta = 0;
  SoftWallResult one_sided;
  WellResult well;
  PerturbativeResult theory;
};

class SoftCommand : public Command {
 public:
  explicit SoftCommand(CLI::App& parent) {
    app_ = parent.add_subcommand(
        "soft",
        "A chain hitting a soft wall, solved exactly, beside the paper's perturbation theory\n"
        "(Sec. V). Models: one-sided (force -zeta x_1 while x_1 < 0, the physical wall; exact\n"
        "piecewise normal modes) or well (H_I = zeta x_1^2 / 2 on both sides, the paper's model;\n"
        "eta after half a period of the lowest mode). Also prints Eq. 20 (any chain) and Eq. 21\n"
        "(homogeneous chains) as eta_perturbative and eta_asymptotic.");
    app_->footer(
        "Examples:\n"
        "  restitution soft --n 100 --zeta 1e-4 --json\n"
        "  restitution soft --preset cushioned --n 33 --zeta 5 --model well\n"
        "  restitution soft --n 50 --zeta-scan 1e-6:1e4:41 --out out/scan   (zeta_scan.csv)\n"
        "Units: zeta in m/t0^2 (springs k in the same units). Exit codes as for `hard`.");
    const auto help = [](const char* name) { return option_help(OptionGroup::soft, name); };
    chain_.add_to(*app_);
    zeta_opt_ = app_->add_option("--zeta", zeta_, help("zeta"))->check(positive_finite());
    app_->add_option("--model", model_, help("model") + " (default one-sided)")
        ->check(CLI::IsMember(enum_names<SoftModel>()))
        ->default_str("one-sided");
    app_->add_option("--velocity", velocity_, help("velocity") + " (default 1)")
        ->check(positive_finite());
    checkpoint_opt_ =
        app_->add_option("--checkpoint", checkpoint_, option_help(OptionGroup::hard, "checkpoint"));
    every_opt_ =
        app_->add_option("--checkpoint-every", checkpoint_every_,
                         option_help(OptionGroup::hard, "checkpoint-every") + " (default 60)")
            ->check(positive_finite());
    resume_opt_ = app_->add_option("--resume", resume_, option_help(OptionGroup::hard, "resume"))
                      ->check(CLI::ExistingFile);
    app_->add_option("--max-impacts", max_impacts_, help("max-impacts"))
        ->check(unsigned_integer())
        ->check(CLI::Range(std::size_t{1}, std::numeric_limits<std::size_t>::max()));
    app_->add_flag("--json", json_, "Print one JSON object on stdout instead of the summary");
    app_->add_flag("--jsonl", jsonl_,
                   "Print the JSON object on one line (JSON Lines: one result per line)");
    scan_opt_ =
        app_->add_option("--zeta-scan", scan_,
                         "FROM:TO:COUNT: eta(zeta) at COUNT log-spaced zeta, as CSV (both models, "
                         "Eq. 20, Eq. 21) on stdout or into --out/zeta_scan.csv");
    out_opt_ = app_->add_option("--out", out_, "Directory for zeta_scan.csv (with --zeta-scan)");
    app_->add_flag("--force", force_,
                   "Write into --out even if it holds files (they are overwritten); let "
                   "--checkpoint replace a file that is not a checkpoint");
    thermal_.add_to(*app_);
  }

  CLI::App* app() const override { return app_; }

  void check() const override {
    const bool scanning = scan_opt_->count() > 0;
    const bool well = from_string<SoftModel>(model_, "--model") == SoftModel::well;
    if (every_opt_->count() > 0 && checkpoint_opt_->count() == 0 && resume_opt_->count() == 0)
      throw InputError("--checkpoint-every", "needs --checkpoint or --resume");
    if ((checkpoint_opt_->count() > 0 || resume_opt_->count() > 0) && (scanning || well))
      throw InputError(checkpoint_opt_->count() > 0 ? "--checkpoint" : "--resume",
                       "applies to one one-sided run (the well and the scan are closed forms)");
    if (resume_opt_->count() > 0) {
      for (const char* name :
           {"--preset", "--n", "--k", "--ratio", "--seed", "--spread", "--mass-spread", "--chain",
            "--solver", "--velocity", "--zeta", "--max-impacts"}) {
        if (app_->get_option(name)->count() > 0) {
          throw InputError(name, "comes from the checkpoint with --resume");
        }
      }
      check_checkpoint();
      return;
    }
    thermal_.check();
    if (thermal_.thermal()) {
      for (CLI::Option* o : {scan_opt_, checkpoint_opt_, every_opt_}) {
        if (o->count() > 0)
          throw InputError(o->get_name(), "is not available with --initial thermal");
      }
      if (well) throw InputError("--model", "--initial thermal runs the one-sided wall");
      if (out_opt_->count() > 0 && !thermal_.sampling())
        throw InputError("--out", "needs --samples (or --zeta-scan)");
    }
    if (scanning && zeta_opt_->count() > 0)
      throw InputError("--zeta", "conflicts with --zeta-scan");
    if (!scanning && zeta_opt_->count() == 0)
      throw InputError("--zeta", "is required (or --zeta-scan)");
    if (out_opt_->count() > 0 && !scanning && !thermal_.sampling())
      throw InputError("--out", "needs --zeta-scan");
    if (scanning && (json_ || jsonl_))
      throw InputError(json_ ? "--json" : "--jsonl",
                       "conflicts with --zeta-scan (which writes CSV)");
    if (scanning) parse_scan(scan_, "--zeta-scan");
    from_string<SoftModel>(model_, "--model");
    chain_.check();
    check_checkpoint();
  }

  // As `hard`'s: the checkpoint's file refused before the run rather than at its first write.
  void check_checkpoint() const {
    if (checkpoint_opt_->count() > 0) {
      check_checkpoint_target(checkpoint_, force_, {chain_.chain_file});
    } else if (resume_opt_->count() > 0) {
      check_checkpoint_free(resume_);  // (whether it is a checkpoint, reading it tells)
    }
  }

  int run() override {
    check();
    // Held from here on, before the spectrum: a second run on the same file refuses at once.
    std::optional<CheckpointLock> lock;
    if (checkpoint_opt_->count() > 0 || resume_opt_->count() > 0)
      lock.emplace(checkpoint_opt_->count() > 0 ? checkpoint_ : resume_);
    if (force_ && checkpoint_opt_->count() > 0) allow_replacing_checkpoint_target(checkpoint_);
    if (resume_opt_->count() > 0) return run_resumed();
    const bool scanning = scan_opt_->count() > 0;
    const Chain chain = chain_.chain();
    const Spectrum free = [&] {
      SpectrumProgressLine line;
      return spectrum(chain, chain_.spectrum_solver(), line.callback());
    }();
    if (thermal_.thermal()) return run_thermal(chain, free);
    return scanning ? run_scan(chain, free, parse_scan(scan_, "--zeta-scan"))
                    : run_one(chain, free);
  }

 private:
  CLI::App* app_ = nullptr;
  ChainOptions chain_;
  double zeta_ = 0, velocity_ = 1.0;
  std::size_t max_impacts_ = 0;
  std::string checkpoint_, resume_;
  double checkpoint_every_ = 60.0;
  CLI::Option *checkpoint_opt_ = nullptr, *every_opt_ = nullptr, *resume_opt_ = nullptr;
  std::string model_ = "one-sided", scan_, out_;
  bool force_ = false;
  bool json_ = false, jsonl_ = false;
  CLI::Option *zeta_opt_ = nullptr, *scan_opt_ = nullptr, *out_opt_ = nullptr;

  ThermalCli thermal_;

  int run_thermal(const Chain& chain, const Spectrum& free) {
    if (thermal_.sampling()) {
      return thermal_.run_samples(
          [&](std::uint64_t seed) {
            const SoftWallResult r =
                soft_wall_thermal(chain, free, zeta_, velocity_, thermal_.temperature, seed);
            return ThermalSample{r.eta, r.velocity_ratio, r.collisions, r.stop_reason};
          },
          chain, chain.total_mass(), velocity_, json_, jsonl_, *app_,
          out_opt_->count() ? out_ : std::string(), force_,
          {{"solver", "soft"}, {"zeta", zeta_}, {"model", "one-sided"}});
    }
    const Stopwatch clock;
    RunProgress progress("soft wall (thermal)", velocity_);
    Row row;
    row.zeta = zeta_;
    row.one_sided = soft_wall_thermal(chain, free, zeta_, velocity_, thermal_.temperature,
                                      thermal_.seed, &progress);
    row.theory = perturbation_theory(chain, free, zeta_);
    thermal_json_ = thermal_.json();
    return report(chain, free.solver, row, false, clock.seconds());
  }
  nlohmann::json thermal_json_ = nullptr;
  nlohmann::json resumed_params_ = nullptr;  // --resume: the resumed run's options in `params`

  Row solve(const Chain& chain, const Spectrum& free, double zeta, bool one_sided,
            bool well) const {
    Row row;
    row.zeta = zeta;
    if (one_sided) {
      SoftWallOptions o;
      o.zeta = zeta;
      o.velocity = velocity_;
      o.max_impacts = max_impacts_;
      o.checkpoint = checkpoint_;
      o.checkpoint_every = checkpoint_every_;
      RunProgress progress("soft wall", velocity_);
      row.one_sided = soft_wall(chain, free, o, &progress);
    }
    if (well) row.well = harmonic_well(chain, free, zeta);
    row.theory = perturbation_theory(chain, free, zeta);
    return row;
  }

  int run_one(const Chain& chain, const Spectrum& free) {
    const bool well = from_string<SoftModel>(model_, "--model") == SoftModel::well;
    const Stopwatch clock;
    const Row row = solve(chain, free, zeta_, !well, well);
    return report(chain, free.solver, row, well, clock.seconds());
  }

  // One run's output: JSON or the summary, and the exit code.
  int report(const Chain& chain, const std::string& solver, const Row& row, bool well,
             double seconds) const {
    const StopReason stop = well ? row.well.stop_reason : row.one_sided.stop_reason;
    if (json_ || jsonl_) {
      nlohmann::json doc = well ? to_json(row.well) : to_json(row.one_sided);
      doc.update(to_json(row.theory));
      doc.update(metadata(chain, velocity_, *app_));
      if (!resumed_params_.is_null()) doc["params"].update(resumed_params_);
      doc["model"] = model_;
      doc["zeta"] = row.zeta;
      doc["spectrum_solver"] = solver;
      if (!thermal_json_.is_null()) doc.update(thermal_json_);
      doc["timing"] = {{"solve_s", seconds}};
      print_json(doc, jsonl_);
    } else {
      fmt::print("soft wall ({}, zeta = {}): {}\n", model_, row.zeta, chain.name);
      if (well) {
        print_summary(row.well);
      } else {
        print_summary(row.one_sided);
      }
      print_summary(row.theory);
      fmt::print("  time: {:.3f} s\n", seconds);
    }
    return exit_code(stop);
  }

  // --resume FILE: the checkpoint's one-sided run, continued.
  int run_resumed() {
    const CheckpointInfo info = read_checkpoint(resume_);
    if (info.solver != "soft")
      throw InputError("--resume", resume_ + " is a checkpoint of `" + info.solver + "`");
    velocity_ = info.velocity;
    resumed_params_ = resumed_params(info);
    resumed_params_["zeta"] = info.zeta;
    resumed_params_["model"] = to_string(SoftModel::one_sided);
    const Stopwatch clock;
    RunProgress progress("soft wall (resumed)", info.velocity);
    Row row;
    row.zeta = info.zeta;
    row.one_sided = resume_soft_wall(resume_, checkpoint_,
                                     every_opt_->count() > 0 ? checkpoint_every_ : 0.0, &progress);
    row.theory = perturbation_theory(info.chain, spectrum(info.chain), info.zeta);
    return report(info.chain, info.spectrum_solver, row, false, clock.seconds());
  }

  int run_scan(const Chain& chain, const Spectrum& free, const Scan& scan) {
    for (const double zeta : {scan.from, scan.to}) {  // refused before any file is touched
      try {
        check_wall_stiffness(chain, zeta);
      } catch (const InputError& e) {
        throw InputError("--zeta-scan", e.message());
      }
    }
    std::optional<files::StreamFile> file;
    if (out_opt_->count() > 0)
      file.emplace(record_directory(out_, force_) / "zeta_scan.csv",
                   files::OutputRule{"--out", "CSV file", true, nullptr});
    std::ostream& out = file ? file->out() : std::cout;
    if (file) out << provenance_comment();
    out << "zeta[m/t0^2],eta_one_sided,inelasticity_one_sided,collisions,contact_time[t0],eta_well,"
           "inelasticity_well,inelasticity_eq20,inelasticity_eq21\n";
    out.precision(17);
    bool all_proved = true;
    ProgressLine line("zeta scan");
    for (std::size_t i = 0; i < scan.count; ++i) {
      if (interrupted()) return exit_code(StopReason::interrupted, "the scan");
      const double zeta = scan.value(i);
      const Row row = solve(chain, free, zeta, true, true);
      if (interrupted()) return exit_code(StopReason::interrupted, "the scan");  // (no half row)
      all_proved = all_proved && is_final(row.one_sided.stop_reason);
      out << zeta << ',' << row.one_sided.eta << ',' << row.one_sided.inelasticity << ','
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
      line.update(static_cast<double>(i + 1) / static_cast<double>(scan.count),
                  "zeta " + std::to_string(i + 1) + " of " + std::to_string(scan.count));
    }
    if (file) file->close();
    return exit_code(all_proved ? StopReason::receded : StopReason::horizon);
  }
};

}  // namespace

std::unique_ptr<Command> make_soft_command(CLI::App& parent) {
  return std::make_unique<SoftCommand>(parent);
}

}  // namespace restitution::cli

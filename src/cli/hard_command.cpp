// `restitution hard`: a chain hitting a hard wall, exact normal-mode dynamics (hard_wall.hpp).
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>

#include "chain_options.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "provenance.hpp"
#include "restitution/checkpoint.hpp"
#include "restitution/errors.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/io.hpp"
#include "restitution/recorders.hpp"
#include "restitution/schema.hpp"
#include "restitution/thermal.hpp"
#include "restitution/threads.hpp"
#include "restitution/version.hpp"
#include "thermal_options.hpp"

namespace restitution::cli {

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
      throw InputError("--modes", "expected mode numbers 1.." + std::to_string(n) +
                                      " separated by commas (1 = c.m. mode), got '" + item + "'");
    }
    modes.push_back(static_cast<std::size_t>(j - 1));
  }
  return modes;
}

// A recorder's InputError names its parameter; the CLI names the flag.
template <class F>
auto as_flag_error(F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    if (e.field() != "record_dt") throw;
    throw InputError("--record-dt", e.message());
  }
}

class HardCommand : public Command {
 public:
  explicit HardCommand(CLI::App& parent) {
    app_ = parent.add_subcommand(
        "hard",
        "A chain hitting a hard wall at x = 0, solved exactly by the normal-mode mapping\n"
        "(paper Eqs. 8-13). Initial state: unstrained, every particle at -v_c, particle 1 at the\n"
        "wall at t = 0. Prints eta = K_a/K_b (translational kinetic energy after/before) and the\n"
        "per-impact story; the run ends when a bound proves no further impact is possible.");
    app_->footer(
        "Examples:\n"
        "  restitution hard --n 9 --k 8                         the paper's Fig. 2-4 chain\n"
        "  restitution hard --preset cushioned --n 33 --ratio 0.2 --json\n"
        "  restitution hard --chain chain.json --record impacts,modes --out out/run1\n"
        "Units: m = a = v_c = 1; times in t0 (= a/v_c at the default --velocity 1), energies in\n"
        "m a^2/t0^2.\n"
        "Exit codes: 0 done (end proved), 2 bad input (one line on stderr), 3 stopped before the\n"
        "end was proved (--max-impacts), 1 internal error.");
    const auto help = [](const char* name) { return option_help(OptionGroup::hard, name); };
    chain_.add_to(*app_);
    app_->add_option("--velocity", velocity_, help("velocity") + " (default 1)")
        ->check(positive_finite());
    app_->add_flag("--json", json_, "Print one JSON object on stdout instead of the summary");
    app_->add_flag("--jsonl", jsonl_,
                   "Print the JSON object on one line (JSON Lines: one result per line)");
    record_opt_ = app_->add_option("--record", record_, help("record"))
                      ->delimiter(',')
                      ->check(CLI::IsMember({"impacts", "modes", "trajectory"}));
    out_opt_ = app_->add_option("--out", out_, "Directory for --record files (default out/)");
    app_->add_flag("--force", force_,
                   "Write into --out even if it holds files (they are overwritten); let "
                   "--checkpoint replace a file that is not a checkpoint");
    modes_opt_ = app_->add_option("--modes", modes_, help("modes"));
    dt_opt_ =
        app_->add_option("--record-dt", record_dt_, help("record-dt"))->check(positive_finite());
    app_->add_option("--precision", precision_, help("precision") + " (default double)")
        ->check(CLI::IsMember(enum_names<Precision>()));
    app_->add_flag("--reference", reference_, help("reference"));
    app_->add_flag("--check-digits", check_digits_, help("check-digits"));
    app_->add_option("--engine", engine_, help("engine") + " (default auto)")
        ->check(CLI::IsMember(enum_names<HardWallEngine>()));
    app_->add_option("--max-impacts", max_impacts_, help("max-impacts"))
        ->check(unsigned_integer())
        ->check(CLI::Range(std::size_t{1}, std::numeric_limits<std::size_t>::max()));
    checkpoint_opt_ = app_->add_option("--checkpoint", checkpoint_, help("checkpoint"));
    every_opt_ = app_->add_option("--checkpoint-every", checkpoint_every_,
                                  help("checkpoint-every") + " (default 60)")
                     ->check(positive_finite());
    resume_opt_ = app_->add_option("--resume", resume_, help("resume"))->check(CLI::ExistingFile);
    thermal_.add_to(*app_);
  }

  CLI::App* app() const override { return app_; }

  void check() const override {
    const bool want_modes = wants("modes"), want_traj = wants("trajectory");
    thermal_.check();
    if (thermal_.thermal()) {
      // The thermal runs are on the event-driven kernel (thermal.hpp): impacts only.
      for (const char* name :
           {"--precision", "--reference", "--check-digits", "--engine", "--checkpoint",
            "--checkpoint-every", "--resume", "--modes", "--record-dt"}) {
        if (app_->get_option(name)->count() > 0)
          throw InputError(name, "is not available with --initial thermal");
      }
      if (want_modes || want_traj)
        throw InputError("--record", "--initial thermal records impacts only");
      if (thermal_.sampling() && !record_.empty())
        throw InputError("--record", "applies to one draw, not to --samples (use --out alone)");
      if (out_opt_->count() > 0 && record_.empty() && !thermal_.sampling())
        throw InputError("--out", "needs --record (or --samples)");
      chain_.check();
      return;
    }
    if (out_opt_->count() > 0 && record_.empty()) throw InputError("--out", "needs --record");
    if (modes_opt_->count() > 0 && !want_modes) throw InputError("--modes", "needs --record modes");
    if (dt_opt_->count() > 0 && !want_traj)
      throw InputError("--record-dt", "needs --record trajectory");
    if (from_string<HardWallEngine>(engine_, "--engine") == HardWallEngine::convolution) {
      if (from_string<Precision>(precision_, "--precision") == Precision::extended)
        throw InputError("--engine", "convolution runs in double precision (drop --precision)");
      if (reference_)
        throw InputError("--engine", "convolution has no reference search (drop --reference)");
      if (want_traj)
        throw InputError("--record", "trajectory needs the modes engine (--engine modes)");
      if (modes_opt_->count() > 0)
        throw InputError("--modes",
                         "per-impact mode energies need the modes engine; convolution records "
                         "the final modes only");
    }
    if (from_string<Precision>(precision_, "--precision") == Precision::extended &&
        (want_modes || want_traj)) {
      throw InputError("--precision",
                       "extended runs record impacts only (not modes or trajectory)");
    }
    if (check_digits_ && from_string<Precision>(precision_, "--precision") == Precision::extended)
      throw InputError("--check-digits", "is a second run in extended precision: drop --precision");
    if (check_digits_ && resume_opt_->count() > 0)
      throw InputError("--check-digits", "cannot be combined with --resume");
    if (every_opt_->count() > 0 && checkpoint_opt_->count() == 0 && resume_opt_->count() == 0)
      throw InputError("--checkpoint-every", "needs --checkpoint or --resume");
    if ((checkpoint_opt_->count() > 0 || resume_opt_->count() > 0) && (want_modes || want_traj))
      throw InputError("--record",
                       "with a checkpoint, records impacts only (not modes or "
                       "trajectory: they would miss the part before a resume)");
    if (resume_opt_->count() > 0) {
      // The run's inputs come from the file.
      for (const char* name :
           {"--preset", "--n", "--k", "--ratio", "--seed", "--spread", "--mass-spread", "--chain",
            "--solver", "--velocity", "--precision", "--reference", "--engine", "--max-impacts"}) {
        if (app_->get_option(name)->count() > 0) {
          throw InputError(name, "comes from the checkpoint with --resume");
        }
      }
      check_checkpoint();
      return;
    }
    chain_.check();
    check_checkpoint();
  }

  int run() override {
    check();
    // Held from here on, before the spectrum: a second run on the same file refuses at once.
    std::optional<CheckpointLock> lock;
    if (checkpoint_opt_->count() > 0 || resume_opt_->count() > 0)
      lock.emplace(checkpoint_opt_->count() > 0 ? checkpoint_ : resume_);
    if (force_ && checkpoint_opt_->count() > 0) allow_replacing_checkpoint_target(checkpoint_);
    if (resume_opt_->count() > 0) return run_resumed();
    const bool want_modes = wants("modes"), want_traj = wants("trajectory");
    HardWallOptions options;
    options.velocity = velocity_;
    options.max_impacts = max_impacts_;
    options.precision = from_string<Precision>(precision_, "--precision");
    options.engine = from_string<HardWallEngine>(engine_, "--engine");
    // Extended precision checks the digits of the double result on the reference search.
    options.reference = reference_ || options.precision == Precision::extended;
    options.checkpoint = checkpoint_;
    options.checkpoint_every = checkpoint_every_;

    const Chain chain = chain_.chain();
    if (thermal_.thermal()) return run_thermal(chain);
    announce_large_run(chain.size(), options.precision == Precision::extended,
                       chosen_engine(chain, options) == HardWallEngine::convolution);
    if (chain_.spectrum_solver() == SpectrumSolver::closed_form && !chain.homogeneous()) {
      throw InputError("--solver",
                       "closed-form needs a homogeneous chain (equal masses and springs)");
    }
    if (want_traj && chain.size() > max_normal_modes_size) {
      throw InputError("--record",
                       "trajectory needs n <= " + std::to_string(max_normal_modes_size));
    }
    const Stopwatch clock;
    const Spectrum spectrum = [&] {
      SpectrumProgressLine line;
      return restitution::spectrum(chain, chain_.spectrum_solver(), line.callback());
    }();
    const double spectrum_s = clock.seconds();

    std::optional<ModeEnergyRecorder> mode_energies;
    std::optional<FinalModeRecorder> final_modes;
    std::optional<TrajectoryRecorder> trajectory;
    if (want_modes) {
      // The convolution engine has the modes at the end only: final_modes.csv, no per-impact file.
      if (chosen_engine(chain, options) != HardWallEngine::convolution)
        mode_energies.emplace(parse_modes(modes_, chain.size()));
      final_modes.emplace();
    }
    if (want_traj) {
      const double dt =
          record_dt_ > 0 ? record_dt_ : 2.0 * std::numbers::pi / spectrum.omega.back() / 20.0;
      as_flag_error([&] { return &trajectory.emplace(chain, dt); });
    }
    RunProgress progress("hard wall", velocity_);
    ObserverList observers{&progress, mode_energies ? &*mode_energies : nullptr,
                           final_modes ? &*final_modes : nullptr,
                           trajectory ? &*trajectory : nullptr};
    const HardWallResult result =
        as_flag_error([&] { return hard_wall(chain, spectrum, options, &observers); });
    const double dynamics_s = clock.seconds() - spectrum_s;

    Report report{chain,
                  velocity_,
                  spectrum.solver,
                  precision_,
                  options.reference,
                  spectrum_s,
                  dynamics_s,
                  chosen_engine(chain, options)};
    if (check_digits_) report.digits = digits_check(chain, spectrum, options, result);
    write_records(result, chain, velocity_, mode_energies ? &*mode_energies : nullptr,
                  final_modes ? &*final_modes : nullptr, &spectrum,
                  trajectory ? &trajectory->trajectory() : nullptr);
    print(result, report);
    return exit_code(result.stop_reason);
  }

 private:
  CLI::App* app_ = nullptr;
  ChainOptions chain_;
  double velocity_ = 1.0;
  bool json_ = false, jsonl_ = false;
  std::vector<std::string> record_;
  bool force_ = false;
  std::string out_ = "out";
  std::string modes_;
  double record_dt_ = 0.0;
  std::size_t max_impacts_ = 0;
  std::string precision_ = "double", engine_ = "auto";
  bool reference_ = false, check_digits_ = false;
  std::string checkpoint_, resume_;
  double checkpoint_every_ = 60.0;
  CLI::Option *checkpoint_opt_ = nullptr, *every_opt_ = nullptr, *resume_opt_ = nullptr;
  CLI::Option *record_opt_ = nullptr, *out_opt_ = nullptr, *modes_opt_ = nullptr,
              *dt_opt_ = nullptr;

  bool wants(const char* name) const {
    return std::find(record_.begin(), record_.end(), name) != record_.end();
  }

  // The file the run will write checkpoints to (--checkpoint, or the --resume file it continues),
  // refused now rather than at the run's first checkpoint: never the chain file, a FIFO or
  // another kind's file (without --force), nor one another run is writing.
  void check_checkpoint() const {
    if (checkpoint_opt_->count() > 0) {
      check_checkpoint_target(checkpoint_, force_, {chain_.chain_file});
    } else if (resume_opt_->count() > 0) {
      check_checkpoint_free(resume_);  // (whether it is a checkpoint, reading it tells)
    }
  }

  struct Report {  // what the output says about the run besides its result
    const Chain& chain;
    double velocity;
    std::string spectrum_solver, precision;
    bool reference;
    double spectrum_s, dynamics_s;
    HardWallEngine engine;            // the engine that ran (auto resolved)
    nlohmann::json digits = nullptr;  // --check-digits
    nlohmann::json params = nullptr;  // --resume: the resumed run's options, over the CLI's
  };

  // --check-digits: the same run in long double on the reference search, and the digits of eta
  // the two share, -log10 |eta - eta_extended| / eta (17 when they are equal).
  static nlohmann::json digits_check(const Chain& chain, const Spectrum& spectrum,
                                     HardWallOptions options, const HardWallResult& standard) {
    options.precision = Precision::extended;
    options.reference = true;
    options.engine = HardWallEngine::modes;
    options.checkpoint.clear();
    RunProgress progress("hard wall, extended precision check", options.velocity);
    const HardWallResult extended =
        as_flag_error([&] { return hard_wall(chain, spectrum, options, &progress); });
    const double difference = std::abs(standard.eta - extended.eta);
    const double digits =
        difference > 0 ? std::min(17.0, -std::log10(difference / std::abs(extended.eta))) : 17.0;
    return {{"eta_extended", extended.eta},
            {"collisions_extended", extended.collisions},
            {"difference", difference},
            {"digits", digits},
            {"stop_reason_extended", to_string(extended.stop_reason)}};
  }

  void write_records(const HardWallResult& result, const Chain& chain, double velocity,
                     const ModeEnergyRecorder* mode_energies, const FinalModeRecorder* final_modes,
                     const Spectrum* spectrum, const Trajectory* trajectory) const {
    if (record_.empty()) return;
    const std::filesystem::path dir = record_directory(out_, force_);
    if (wants("impacts")) {
      write_impacts_csv(dir / "impacts.csv", result.impact_times, result.impact_speeds, chain,
                        velocity, provenance_comment());
    }
    if (mode_energies)
      write_mode_energies_csv(dir / "mode_energies.csv", *mode_energies, provenance_comment());
    if (final_modes)
      write_final_modes_csv(dir / "final_modes.csv", *final_modes, *spectrum, provenance_comment());
    if (trajectory) write_trajectory_csv(dir / "trajectory.csv", *trajectory, provenance_comment());
  }

  void print(const HardWallResult& result, const Report& r) const {
    const Chain& chain = r.chain;
    const double spectrum_s = r.spectrum_s, dynamics_s = r.dynamics_s;
    if (json_ || jsonl_) {
      const double impacts = static_cast<double>(result.collisions);
      nlohmann::json doc = to_json(result);
      doc.update(metadata(chain, r.velocity, *app_));
      if (!r.params.is_null()) doc["params"].update(r.params);
      doc["spectrum_solver"] = r.spectrum_solver;
      doc["precision"] = r.precision;
      doc["search"] = r.reference ? "reference" : "fast";
      doc["engine"] = to_string(r.engine);
      doc["threads"] = max_threads();
      doc["threads_used"] = threads_used();
      if (!r.digits.is_null()) doc["check_digits"] = r.digits;
      doc["timing"] = {
          {"spectrum_s", spectrum_s},
          {"dynamics_s", dynamics_s},
          {"ns_per_impact_mode", dynamics_s * 1e9 / (impacts * static_cast<double>(chain.size()))},
          {"passes_per_impact", static_cast<double>(result.passes) / impacts}};
      print_json(doc, jsonl_);
    } else {
      fmt::print("hard wall: {}\n", chain.name);
      print_summary(result);
      fmt::print("  time: spectrum ({}) {:.3f} s, dynamics {:.3f} s\n", r.spectrum_solver,
                 spectrum_s, dynamics_s);
      if (!r.digits.is_null()) {
        fmt::print(
            "  check_digits: extended precision eta = {:.17g} (f = {}); the two share "
            "{:.1f} digits of eta\n",
            r.digits["eta_extended"].get<double>(),
            r.digits["collisions_extended"].get<std::size_t>(), r.digits["digits"].get<double>());
      }
    }
  }

  ThermalCli thermal_;

  // --initial thermal: one draw (the usual result and records), or --samples draws.
  int run_thermal(const Chain& chain) const {
    const Stopwatch clock;
    const Spectrum spectrum = restitution::spectrum(chain, chain_.spectrum_solver());
    const double spectrum_s = clock.seconds();
    if (thermal_.sampling()) {
      return thermal_.run_samples(
          [&](std::uint64_t seed) {
            const HardWallResult r =
                hard_wall_thermal(chain, spectrum, velocity_, thermal_.temperature, seed);
            return ThermalSample{r.eta, r.velocity_ratio, r.collisions, r.stop_reason};
          },
          chain, chain.total_mass(), velocity_, json_, jsonl_, *app_,
          out_opt_->count() ? out_ : std::string(), force_, {{"solver", "hard"}});
    }
    RunProgress progress("hard wall (thermal)", velocity_);
    const HardWallResult result = hard_wall_thermal(chain, spectrum, velocity_,
                                                    thermal_.temperature, thermal_.seed, &progress);
    write_records(result, chain, velocity_, nullptr, nullptr, nullptr, nullptr);
    if (json_ || jsonl_) {
      nlohmann::json doc = to_json(result);
      doc.update(metadata(chain, velocity_, *app_));
      doc.update(thermal_.json());
      doc["spectrum_solver"] = spectrum.solver;
      doc["engine"] = "event-driven (thermal)";
      doc["timing"] = {{"spectrum_s", spectrum_s}, {"dynamics_s", clock.seconds() - spectrum_s}};
      print_json(doc, jsonl_);
    } else {
      fmt::print("hard wall, thermal (T = {}, seed {}): {}\n", thermal_.temperature, thermal_.seed,
                 chain.name);
      print_summary(result);
      fmt::print("  time: {:.3f} s\n", clock.seconds());
    }
    return exit_code(result.stop_reason);
  }

  // --resume FILE: the checkpoint's run, continued; its inputs come from the file.
  int run_resumed() {
    const CheckpointInfo info = read_checkpoint(resume_);
    if (info.solver != "hard")
      throw InputError("--resume", resume_ + " is a checkpoint of `" + info.solver + "`");
    if (info.isa != instruction_set() || info.version != std::string(version)) {
      std::fprintf(stderr,
                   "warning: %s was written by restitution %s (isa: %s); this is %s (isa: "
                   "%s): the result may differ from the uninterrupted run in the last bits\n",
                   resume_.c_str(), info.version.c_str(), info.isa.c_str(), version,
                   instruction_set());
    }
    const Stopwatch clock;
    RunProgress progress("hard wall (resumed)", info.velocity);
    const HardWallResult result = resume_hard_wall(
        resume_, checkpoint_, every_opt_->count() > 0 ? checkpoint_every_ : 0.0, &progress);
    write_records(result, info.chain, info.velocity, nullptr, nullptr, nullptr, nullptr);
    Report report{info.chain,     info.velocity, info.spectrum_solver, to_string(info.precision),
                  info.reference, 0.0,           clock.seconds(),      info.engine};
    report.params = resumed_params(info);
    report.params["precision"] = to_string(info.precision);
    report.params["reference"] = info.reference;
    report.params["engine"] = to_string(info.engine);
    print(result, report);
    return exit_code(result.stop_reason);
  }
};

}  // namespace

std::unique_ptr<Command> make_hard_command(CLI::App& parent) {
  return std::make_unique<HardCommand>(parent);
}

}  // namespace restitution::cli

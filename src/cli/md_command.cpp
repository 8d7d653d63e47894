// `restitution md`: molecular dynamics of the same chains (md.hpp), the paper's cross-check.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <tuple>

#include "chain_options.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "plotting.hpp"
#include "progress.hpp"
#include "provenance.hpp"
#include "restitution/errors.hpp"
#include "restitution/exact.hpp"
#include "restitution/files.hpp"
#include "restitution/io.hpp"
#include "restitution/md.hpp"
#include "restitution/recorders.hpp"
#include "restitution/schema.hpp"
#include "scan.hpp"
#include "thermal_options.hpp"

namespace restitution::cli {
namespace {

class MdCommand : public Command {
 public:
  explicit MdCommand(CLI::App& parent) {
    app_ = parent.add_subcommand(
        "md",
        "Molecular dynamics of the chain in particle coordinates (paper Sec. II, last paragraph):\n"
        "Euler-Cromer or velocity Verlet, against a hard wall, a one-sided soft wall (force\n"
        "-zeta x_1 while x_1 < 0) or a harmonic well (zeta x_1^2 / 2). Same initial state as\n"
        "`hard`. The run ends when the state proves no further contact (hard, soft), or after\n"
        "--duration (well). Nonlinear bonds (--bond) beyond the paper: conventions.md.");
    app_->footer(
        "Examples:\n"
        "  restitution md --n 100 --integrator euler-cromer --compare     the paper's check\n"
        "  restitution md --preset cushioned --n 33 --wall soft --zeta 50 --json\n"
        "  restitution md --n 20 --bond fpu-beta --beta 1 --velocity-scan 0.01:3:13 --out scan\n"
        "Units: m = a = v_c = 1; times in t0 (= a/v_c at the default --velocity 1). Exit codes as\n"
        "for `hard`.");
    const auto help = [](const char* name) { return option_help(OptionGroup::md, name); };
    chain_.add_to(*app_);
    app_->add_option("--integrator", integrator_, help("integrator"))
        ->check(CLI::IsMember(enum_names<Integrator>()))
        ->default_str("velocity-verlet");
    app_->add_option("--dt", dt_, help("dt"))->check(positive_finite());
    app_->add_option("--wall", wall_, help("wall"))
        ->check(CLI::IsMember(enum_names<WallKind>()))
        ->default_str("hard");
    zeta_opt_ = app_->add_option("--zeta", zeta_, help("zeta"))->check(positive_finite());
    app_->add_option("--impact", impact_, help("impact"))
        ->check(CLI::IsMember(enum_names<ImpactRule>()))
        ->default_str("auto");
    app_->add_option("--velocity", velocity_, help("velocity") + " (default 1)")
        ->check(positive_finite());
    app_->add_option("--duration", duration_, help("duration"))->check(positive_finite());
    app_->add_option("--bond", bond_, help("bond"))
        ->check(CLI::IsMember(enum_names<BondKind>()))
        ->default_str("harmonic");
    for (const auto& [flag, name, target] :
         {std::tuple{"--alpha", "alpha", &alpha_}, {"--beta", "beta", &beta_}}) {
      app_->add_option(flag, *target, help(name))
          ->check(number_in(-std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::infinity(), false, false));
    }
    for (const auto& [flag, name, target] : {std::tuple{"--toda-a", "toda-a", &toda_a_},
                                             {"--toda-b", "toda-b", &toda_b_},
                                             {"--epsilon", "epsilon", &epsilon_},
                                             {"--hertz-k", "hertz-k", &hertz_k_}}) {
      app_->add_option(flag, *target, help(name))->check(positive_finite());
    }
    scan_opt_ = app_->add_option("--velocity-scan", scan_, help("velocity-scan"));
    thermal_.add_to(*app_);
    app_->add_flag("--json", json_, "Print one JSON object on stdout instead of the summary");
    app_->add_flag("--jsonl", jsonl_,
                   "Print the JSON object on one line (JSON Lines: one result per line)");
    app_->add_flag("--compare", compare_,
                   "Also run the exact normal-mode solver and report the difference");
    app_->add_option(
            "--record", record_,
            "Records to write into --out: impacts (impacts.csv; soft walls: contact starts), "
            "trajectory (trajectory.csv: x_i(t))")
        ->delimiter(',')
        ->check(CLI::IsMember({"impacts", "trajectory"}));
    out_opt_ = app_->add_option("--out", out_, "Directory for --record files (default out/)");
    app_->add_flag("--force", force_,
                   "Write into --out even if it holds files (they are overwritten)");
    record_dt_opt_ =
        app_->add_option("--record-dt", record_dt_, help("record-dt"))->check(positive_finite());
  }

  CLI::App* app() const override { return app_; }

  void check() const override {
    const bool scanning = scan_opt_->count() > 0;
    if (out_opt_->count() > 0 && record_.empty() && !scanning && !thermal_.sampling())
      throw InputError("--out", "needs --record or --velocity-scan");
    if (scanning) {
      parse_scan(scan_, "--velocity-scan");
      if (app_->get_option("--velocity")->count() > 0)
        throw InputError("--velocity", "conflicts with --velocity-scan");
      if (!record_.empty())
        throw InputError("--record", "applies to one run, not to --velocity-scan");
      if (compare_) throw InputError("--compare", "applies to one run, not to --velocity-scan");
    }
    from_string<BondKind>(bond_, "--bond");
    thermal_.check();
    if (thermal_.sampling() && (scanning || !record_.empty() || compare_))
      throw InputError("--samples",
                       "runs draws of one setting (no --velocity-scan, --record or "
                       "--compare)");
    if (record_dt_opt_->count() > 0 && !wants("trajectory"))
      throw InputError("--record-dt", "needs --record trajectory");
    from_string<Integrator>(integrator_, "--integrator");
    const WallKind wall = from_string<WallKind>(wall_, "--wall");
    const ImpactRule impact = from_string<ImpactRule>(impact_, "--impact");
    if (wall == WallKind::hard && zeta_opt_->count() > 0) {
      throw InputError("--zeta", "applies only to --wall soft or well");
    }
    if (wall != WallKind::hard && zeta_opt_->count() == 0) {
      throw InputError("--zeta", "--wall " + wall_ + " needs a stiffness --zeta");
    }
    if (wall == WallKind::well && impact != ImpactRule::automatic) {
      throw InputError("--impact",
                       "applies only to --wall hard or soft (the well has no crossing)");
    }
    chain_.check();
  }

  int run() override {
    check();
    const bool want_impacts = wants("impacts"), want_traj = wants("trajectory");
    const Chain chain = chain_.chain();
    MdOptions options;
    options.integrator = from_string<Integrator>(integrator_, "--integrator");
    options.wall = from_string<WallKind>(wall_, "--wall");
    options.impact = from_string<ImpactRule>(impact_, "--impact");
    options.zeta = options.wall == WallKind::hard ? 0.0 : zeta_;
    options.velocity = velocity_;
    options.dt = dt_;
    options.duration = duration_;
    options.bond = from_string<BondKind>(bond_, "--bond");
    options.alpha = alpha_;
    options.beta = beta_;
    options.toda_a = toda_a_;
    options.toda_b = toda_b_;
    options.epsilon = epsilon_;
    options.hertz_k = hertz_k_;
    options.thermal = thermal_.thermal();
    options.temperature = thermal_.temperature;
    options.seed = thermal_.seed;
    if (thermal_.sampling()) {
      return thermal_.run_samples(
          [&](std::uint64_t seed) {
            MdOptions one = options;
            one.seed = seed;
            const MdResult r = md(chain, one);
            return ThermalSample{r.eta, r.velocity_ratio, r.collisions, r.stop_reason};
          },
          chain, chain.total_mass(), velocity_, json_, jsonl_, *app_,
          out_opt_->count() ? out_ : std::string(), force_,
          {{"solver", "md"}, {"bond", bond_json(options)}});
    }
    if (scan_opt_->count() > 0)
      return run_scan(chain, options, parse_scan(scan_, "--velocity-scan"));

    std::optional<TrajectoryRecorder> trajectory;
    if (want_traj) {
      const double step = dt_ > 0 ? dt_ : default_md_step(chain, options);
      trajectory.emplace(chain, record_dt_ > 0 ? record_dt_ : 100.0 * step);
    }
    RunProgress progress("md", velocity_);
    ObserverList observers{&progress, trajectory ? &*trajectory : nullptr};

    const Stopwatch clock;
    MdResult result;
    try {
      result = md(chain, options, &observers);
    } catch (const InputError& e) {
      if (e.field() != "record_dt") throw;
      throw InputError("--record-dt", e.message());
    }
    const double md_s = clock.seconds();

    std::optional<ExactResult> exact;
    double exact_s = 0;
    if (compare_) {
      const Stopwatch exact_clock;
      exact = exact_eta(chain, options.wall, options.zeta, velocity_, chain_.spectrum_solver());
      exact_s = exact_clock.seconds();
    }
    if (!record_.empty()) {
      const std::filesystem::path dir = record_directory(out_, force_);
      if (want_impacts)
        write_impacts_csv(dir / "impacts.csv", result.impact_times, result.impact_speeds, chain,
                          velocity_, provenance_comment());
      if (want_traj)
        write_trajectory_csv(dir / "trajectory.csv", trajectory->trajectory(),
                             provenance_comment());
    }

    const char* rule = options.wall == WallKind::well ? "none" : to_string(result.impact_rule);
    if (json_ || jsonl_) {
      nlohmann::json doc = to_json(result);
      doc.update(metadata(chain, velocity_, *app_));
      doc["integrator"] = to_string(options.integrator);
      doc["bond"] = bond_json(options);
      doc.update(thermal_.json());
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
      print_json(doc, jsonl_);
    } else {
      fmt::print("md ({}, {} bonds, {} wall{}, impact rule {}): {}\n",
                 to_string(options.integrator), to_string(options.bond), to_string(options.wall),
                 options.wall == WallKind::hard ? "" : fmt::format(", zeta = {}", options.zeta),
                 rule, chain.name);
      print_summary(result);
      if (exact) {
        fmt::print("  eta_exact                    {:.15g}   {} (difference {:.3e}; {})\n",
                   exact->eta, exact->model, result.eta - exact->eta,
                   to_string(exact->stop_reason));
      }
      fmt::print("  time: md {:.3f} s{}\n", md_s,
                 exact ? fmt::format(", exact {:.3f} s", exact_s) : "");
    }
    // Both answers must be final: a comparison with an unfinished exact run is no comparison.
    if (exact && !is_final(exact->stop_reason) && is_final(result.stop_reason)) {
      return exit_code(exact->stop_reason, "the exact solver (--compare)");
    }
    return exit_code(result.stop_reason);
  }

 private:
  CLI::App* app_ = nullptr;
  ChainOptions chain_;
  std::string integrator_ = "velocity-verlet", wall_ = "hard", impact_ = "auto";
  std::string bond_ = "harmonic", scan_;
  double alpha_ = 0.0, beta_ = 0.0, toda_a_ = 0.0, toda_b_ = 0.0, epsilon_ = 0.0, hertz_k_ = 0.0;
  CLI::Option* scan_opt_ = nullptr;
  ThermalCli thermal_;

  // The bond and the parameters given (0: from the chain's k, md.hpp).
  static nlohmann::json bond_json(const MdOptions& o) {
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
  // then the figure; --json prints the rows as one object as well.
  int run_scan(const Chain& chain, MdOptions options, const Scan& scan) const {
    for (const double v : {scan.from, scan.to}) {  // refused before any file is touched
      options.velocity = v;
      try {
        check_md_options(chain, options);
      } catch (const InputError& e) {
        throw InputError(e.field() == "velocity" ? "velocity_scan" : e.field(),
                         e.message() + " (at --velocity-scan v = " + format_number(v) + ")");
      }
    }
    const std::filesystem::path dir = record_directory(out_, force_);
    const std::filesystem::path path = dir / "velocity_scan.csv";
    files::StreamFile file(path, {"--out", "CSV file", true, nullptr});
    std::ostream& out = file.out();
    out << provenance_comment();
    out << "velocity[a/"
           "t0],eta,velocity_ratio,collisions,contact_time[t0],energy_drift,steps,dt[t0],"
           "stop_reason\n";
    out.precision(17);
    nlohmann::json rows = nlohmann::json::array();
    StopReason worst = StopReason::receded;
    ProgressLine line("velocity scan");
    const Stopwatch clock;
    for (std::size_t i = 0; i < scan.count; ++i) {
      if (interrupted()) return exit_code(StopReason::interrupted, "the scan");
      options.velocity = scan.value(i);
      const MdResult r = md(chain, options);
      if (r.stop_reason == StopReason::interrupted)
        return exit_code(StopReason::interrupted, "the scan");  // (no half row)
      if (!is_final(r.stop_reason)) worst = r.stop_reason;
      out << options.velocity << ',' << r.eta << ',' << r.velocity_ratio << ',' << r.collisions
          << ',' << r.contact_time << ',' << r.energy_drift << ',' << r.steps << ',' << r.dt << ','
          << to_string(r.stop_reason) << '\n';
      file.flush();  // a killed scan keeps every finished row; a lost one stops the scan
      rows.push_back({{"velocity", options.velocity},
                      {"eta", r.eta},
                      {"collisions", r.collisions},
                      {"energy_drift", r.energy_drift},
                      {"stop_reason", to_string(r.stop_reason)}});
      line.update(static_cast<double>(i + 1) / static_cast<double>(scan.count),
                  "v " + std::to_string(i + 1) + " of " + std::to_string(scan.count));
    }
    file.close();
    const bool drawn = run_script(
        "plot_beyond.py", {"velocity-scan", path.string(), (dir / "velocity_scan").string(),
                           chain.name, to_string(options.bond), to_string(options.integrator)});
    if (json_ || jsonl_) {
      nlohmann::json doc = metadata(chain, scan.from, *app_);
      doc["bond"] = bond_json(options);
      doc["integrator"] = to_string(options.integrator);
      doc["wall"] = to_string(options.wall);
      doc["velocity_scan"] = rows;
      doc["csv"] = path.string();
      doc["timing"] = {{"md_s", clock.seconds()}};
      print_json(doc, jsonl_);
    } else {
      fmt::print("velocity scan ({} bonds, {}): {} speeds from {} to {}\n", to_string(options.bond),
                 chain.name, scan.count, scan.from, scan.to);
      for (const auto& row : rows)
        fmt::print("  v = {:<12.6g} eta = {:.12f}  collisions {}  ({})\n",
                   row["velocity"].get<double>(), row["eta"].get<double>(),
                   row["collisions"].get<std::size_t>(), row["stop_reason"].get<std::string>());
      fmt::print("wrote {}{}\n", path.string(), drawn ? " and velocity_scan.png/.svg/.pdf" : "");
    }
    if (!drawn) return 1;
    return exit_code(worst, "a run of the scan");
  }
  double dt_ = 0.0, zeta_ = 0.0, velocity_ = 1.0, duration_ = 0.0, record_dt_ = 0.0;
  bool json_ = false, jsonl_ = false, compare_ = false;
  std::vector<std::string> record_;
  bool force_ = false;
  std::string out_ = "out";
  CLI::Option *zeta_opt_ = nullptr, *out_opt_ = nullptr, *record_dt_opt_ = nullptr;

  bool wants(const char* name) const {
    return std::find(record_.begin(), record_.end(), name) != record_.end();
  }
};

}  // namespace

std::unique_ptr<Command> make_md_command(CLI::App& parent) {
  return std::make_unique<MdCommand>(parent);
}

}  // namespace restitution::cli

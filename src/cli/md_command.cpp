// `restitution md`: molecular dynamics of the same chains (md.hpp), the paper's cross-check.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "chain_options.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "restitution/errors.hpp"
#include "restitution/exact.hpp"
#include "restitution/io.hpp"
#include "restitution/md.hpp"
#include "restitution/observers.hpp"
#include "restitution/version.hpp"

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
        "--duration (well).");
    app_->footer(
        "Examples:\n"
        "  restitution md --n 100 --integrator euler-cromer --compare     the paper's check\n"
        "  restitution md --preset cushioned --n 33 --wall soft --zeta 50 --json\n"
        "Units: m = a = v_c = 1; times in t0 = a/v_c. Exit codes as for `hard`.");
    chain_.add_to(*app_);
    app_->add_option("--integrator", integrator_,
                     "euler-cromer (order 1, the paper's) or velocity-verlet (order 2)")
        ->check(CLI::IsMember({"euler-cromer", "velocity-verlet"}))
        ->default_str("velocity-verlet");
    app_->add_option(
            "--dt", dt_,
            "Time step, t0 (default 0.001 sqrt(m_min/k_max), with zeta counted for soft walls)")
        ->check(positive_finite());
    app_->add_option("--wall", wall_,
                     "hard, soft (one-sided -zeta x_1 for x_1 < 0) or well (zeta x_1^2/2)")
        ->check(CLI::IsMember({"hard", "soft", "well"}))
        ->default_str("hard");
    zeta_opt_ = app_->add_option("--zeta", zeta_,
                                 "Soft wall stiffness zeta, m/t0^2 (needed by soft and well)")
                    ->check(positive_finite());
    app_->add_option(
            "--impact", impact_,
            "Wall crossings: located (cut the step where x_1 reaches 0: keeps the "
            "integrator's order), step-end (hard: reflect at the end of the step, the paper's; "
            "soft: no cut), auto (Euler-Cromer step-end, Verlet located)")
        ->check(CLI::IsMember({"auto", "located", "step-end"}))
        ->default_str("auto");
    app_->add_option("--velocity", velocity_, "Approach speed v_c, a/t0 (default 1)")
        ->check(positive_finite());
    app_->add_option("--duration", duration_,
                     "Well: run time, t0 (default half the period of its lowest mode). Hard, soft: "
                     "give up after it (default 100 (2 n sqrt(m_max/k_min) + 10))")
        ->check(positive_finite());
    app_->add_flag("--json", json_, "Print one JSON object on stdout instead of the summary");
    app_->add_flag("--compare", compare_,
                   "Also run the exact normal-mode solver and report the difference");
    app_->add_option(
            "--record", record_,
            "Records to write into --out: impacts (impacts.csv; soft walls: contact starts), "
            "trajectory (trajectory.csv: x_i(t))")
        ->delimiter(',')
        ->check(CLI::IsMember({"impacts", "trajectory"}));
    out_opt_ = app_->add_option("--out", out_, "Directory for --record files (default out/)");
    record_dt_opt_ = app_->add_option("--record-dt", record_dt_,
                                      "Trajectory sampling interval, t0 (default: 100 steps)")
                         ->check(positive_finite());
  }

  CLI::App* app() const override { return app_; }

  int run() override {
    const bool want_impacts = wants("impacts"), want_traj = wants("trajectory");
    if (out_opt_->count() > 0 && record_.empty()) throw InputError("--out", "needs --record");
    if (record_dt_opt_->count() > 0 && !want_traj)
      throw InputError("--record-dt", "needs --record trajectory");
    const Chain chain = chain_.chain();
    MdOptions options;
    options.integrator =
        integrator_ == "euler-cromer" ? Integrator::euler_cromer : Integrator::velocity_verlet;
    options.wall = wall_ == "soft"   ? WallKind::soft
                   : wall_ == "well" ? WallKind::well
                                     : WallKind::hard;
    if (options.wall == WallKind::hard && zeta_opt_->count() > 0) {
      throw InputError("--zeta", "applies only to --wall soft or well");
    }
    if (options.wall != WallKind::hard && zeta_opt_->count() == 0) {
      throw InputError("--zeta", "--wall " + wall_ + " needs a stiffness --zeta");
    }
    if (options.wall == WallKind::well && impact_ != "auto") {
      throw InputError("--impact",
                       "applies only to --wall hard or soft (the well has no crossing)");
    }
    options.zeta = options.wall == WallKind::hard ? 0.0 : zeta_;
    options.impact = impact_ == "located"    ? ImpactRule::located
                     : impact_ == "step-end" ? ImpactRule::step_end
                                             : ImpactRule::automatic;
    options.velocity = velocity_;
    options.dt = dt_;
    options.duration = duration_;
    const MdOptions used = resolved(chain, options);

    std::optional<MdTrajectoryRecorder> trajectory;
    if (want_traj) {
      const double every = record_dt_ > 0 ? std::max(1.0, std::round(record_dt_ / used.dt)) : 100.0;
      trajectory.emplace(static_cast<std::size_t>(every));
    }
    ProgressLine progress(chain.size());
    struct Observer : MdObserver {
      ProgressLine* progress = nullptr;
      MdTrajectoryRecorder* trajectory = nullptr;
      void on_impact(const ImpactEvent& e) override { progress->update(e.p); }
      std::size_t sample_every() const override {
        return trajectory ? trajectory->sample_every() : 0;
      }
      void on_sample(double t, const std::vector<double>& x) override {
        trajectory->on_sample(t, x);
      }
    } observer;
    observer.progress = &progress;
    observer.trajectory = trajectory ? &*trajectory : nullptr;

    const auto t0 = std::chrono::steady_clock::now();
    MdResult result;
    try {
      result = run_md(chain, used, &observer);
    } catch (const InputError& e) {
      if (e.field() != "record_dt") throw;
      throw InputError("--record-dt", std::string(e.what()).substr(e.field().size() + 2));
    }
    const double md_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    std::optional<ExactResult> exact;
    double exact_s = 0;
    if (compare_) {
      const auto t1 = std::chrono::steady_clock::now();
      exact = exact_eta(chain, used.wall, used.zeta, used.velocity, chain_.spectrum_solver());
      exact_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    }
    if (!record_.empty()) {
      const std::filesystem::path dir = record_directory(out_);
      if (want_impacts)
        write_impacts_csv(dir / "impacts.csv", result.impact_times, result.impact_speeds, chain,
                          velocity_);
      if (want_traj) write_trajectory_csv(dir / "trajectory.csv", trajectory->trajectory());
    }

    if (json_) {
      nlohmann::json doc = {
          {"n", result.n},
          {"eta", result.eta},
          {"velocity_ratio", result.velocity_ratio},
          {"collisions", result.collisions},
          {"contact_time", result.contact_time},
          {"energy_drift", result.energy_drift},
          {"steps", result.steps},
          {"end_time", result.end_time},
          {"dt", result.dt},
          {"integrator", to_string(used.integrator)},
          {"wall", to_string(used.wall)},
          {"zeta", used.zeta},
          {"impact_rule", used.wall == WallKind::well ? "none" : to_string(used.impact)},
          {"stop_reason", to_string(result.stop_reason)},
          {"chain", chain.name},
          {"velocity", velocity_},
          {"timing",
           {{"md_s", md_s},
            {"ns_per_particle_step",
             md_s * 1e9 / static_cast<double>(result.steps) / static_cast<double>(result.n)}}},
          {"peak_memory_mb", peak_memory_mb()},
          {"version", version},
          {"units", units_json()}};
      if (exact) {
        doc["eta_exact"] = exact->eta;
        doc["eta_difference"] = result.eta - exact->eta;
        doc["collisions_exact"] = exact->collisions;
        doc["exact_model"] = exact->model;
        doc["timing"]["exact_s"] = exact_s;
      }
      std::puts(doc.dump(2).c_str());
    } else {
      fmt::print("md ({}, {} wall{}): {}\n", to_string(used.integrator), to_string(used.wall),
                 used.wall == WallKind::hard ? "" : fmt::format(", zeta = {}", used.zeta),
                 chain.name);
      fmt::print("  eta             {:.12f}   K_a/K_b from the final c.m. velocity\n", result.eta);
      fmt::print("  velocity_ratio  {:.12f}   V_end/v_c\n", result.velocity_ratio);
      fmt::print(
          "  collisions      {}   {}\n", result.collisions,
          used.wall == WallKind::hard ? "impacts of particle 1" : "contact phases (x_1 < 0)");
      fmt::print("  contact_time    {:.8g} t0\n", result.contact_time);
      fmt::print("  energy_drift    {:.3e}   max |E(t)/E_0 - 1|\n", result.energy_drift);
      fmt::print("  steps           {}   dt = {:.6g} t0, ended at t = {:.8g} t0 ({})\n",
                 result.steps, result.dt, result.end_time, to_string(result.stop_reason));
      if (exact) {
        fmt::print("  eta_exact       {:.12f}   {} (difference {:.3e})\n", exact->eta, exact->model,
                   result.eta - exact->eta);
      }
      fmt::print("  time            md {:.3f} s{}\n", md_s,
                 exact ? fmt::format(", exact {:.3f} s", exact_s) : "");
    }
    if (result.stop_reason == MdStop::horizon) {
      std::fprintf(stderr,
                   "warning: gave up at --duration before the end of contact was proved; eta is "
                   "not final\n");
      return 3;
    }
    return 0;
  }

 private:
  CLI::App* app_ = nullptr;
  ChainOptions chain_;
  std::string integrator_ = "velocity-verlet", wall_ = "hard", impact_ = "auto";
  double dt_ = 0.0, zeta_ = 0.0, velocity_ = 1.0, duration_ = 0.0, record_dt_ = 0.0;
  bool json_ = false, compare_ = false;
  std::vector<std::string> record_;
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

// `restitution hard`: a chain hitting a hard wall, exact normal-mode dynamics (hard_wall.hpp).
#include <fmt/core.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>

#include "chain_options.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "restitution/errors.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/io.hpp"
#include "restitution/observers.hpp"
#include "restitution/version.hpp"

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
        "Units: m = a = v_c = 1; times in t0 = a/v_c, energies in m a^2/t0^2.\n"
        "Exit codes: 0 done (end proved), 2 bad input (one line on stderr), 3 stopped before the\n"
        "end was proved (--max-impacts), 1 internal error.");
    chain_.add_to(*app_);
    app_->add_option("--velocity", velocity_,
                     "Approach speed v_c, a/t0 (default 1; eta does not depend on it)")
        ->check(positive_finite());
    app_->add_flag("--json", json_, "Print one JSON object on stdout instead of the summary");
    record_opt_ =
        app_->add_option("--record", record_,
                         "Records to write into --out, comma separated: impacts (impacts.csv: "
                         "t_p, dt_p, v_p), modes (mode_energies.csv: E_j after each impact for "
                         "--modes; final_modes.csv: E_j^(f), omega_j, g_j for all j), trajectory "
                         "(trajectory.csv: x_i(t), n <= 4000)")
            ->delimiter(',')
            ->check(CLI::IsMember({"impacts", "modes", "trajectory"}));
    out_opt_ = app_->add_option("--out", out_, "Directory for --record files (default out/)");
    modes_opt_ =
        app_->add_option("--modes", modes_,
                         "Modes for mode_energies.csv, 1-based (1 = c.m.), e.g. 1,2,3,4 or all "
                         "(default: all for n <= 64, else 1..10)");
    dt_opt_ =
        app_->add_option("--record-dt", record_dt_,
                         "Trajectory time step, t0 (default: 1/20 of the fastest mode's period)")
            ->check(positive_finite());
    app_->add_option("--precision", precision_,
                     "double (default), or extended: the whole mapping in long double (64-bit "
                     "mantissa), ~40x slower; a check of the double result's digits")
        ->check(CLI::IsMember({"double", "extended"}));
    app_->add_flag(
        "--reference", reference_,
        "Use the reference search (about 5 passes over the modes per impact) instead of the "
        "fast path (anchored phases and Taylor models, about 1); same eta to ~1e-13 for "
        "n = 10^3..10^5 (README, Accuracy)");
    app_->add_option(
            "--max-impacts", max_impacts_,
            "Stop after this many impacts (default 100 n + 1000); the result is then not final")
        ->check(CLI::Range(std::size_t{1}, std::numeric_limits<std::size_t>::max()));
  }

  CLI::App* app() const override { return app_; }

  int run() override {
    const bool want_impacts = wants("impacts"), want_modes = wants("modes"),
               want_traj = wants("trajectory");
    if (out_opt_->count() > 0 && record_.empty()) throw InputError("--out", "needs --record");
    if (modes_opt_->count() > 0 && !want_modes) throw InputError("--modes", "needs --record modes");
    if (dt_opt_->count() > 0 && !want_traj)
      throw InputError("--record-dt", "needs --record trajectory");

    const Chain chain = chain_.chain();
    if (chain_.spectrum_solver() == SpectrumSolver::closed_form && !chain.homogeneous()) {
      throw InputError("--solver",
                       "closed-form needs a homogeneous chain (equal masses and springs)");
    }
    const auto t0 = std::chrono::steady_clock::now();
    const Spectrum spectrum = [&] {
      SpectrumProgressLine line;
      return restitution::spectrum(chain, chain_.spectrum_solver(), line.callback());
    }();
    const auto t1 = std::chrono::steady_clock::now();

    RecorderSet recorders;
    if (want_modes) {
      recorders.mode_energies.emplace(parse_modes(modes_, chain.size()));
      recorders.final_modes.emplace();
    }
    if (want_traj) {
      if (chain.size() > max_normal_modes_size) {
        throw InputError("--record",
                         "trajectory needs n <= " + std::to_string(max_normal_modes_size));
      }
      const double dt =
          record_dt_ > 0 ? record_dt_ : 2.0 * std::numbers::pi / spectrum.omega.back() / 20.0;
      recorders.trajectory.emplace(chain, dt);
    }
    ProgressLine progress(chain.size());
    recorders.on_each_impact = [&](const ImpactEvent& e) { progress.update(e.p); };

    HardWallOptions options;
    options.velocity = velocity_;
    options.max_impacts = max_impacts_;
    options.fast_path = !reference_ && precision_ != "extended";  // extended: the reference search
    if (precision_ == "extended" && (want_modes || want_traj)) {
      throw InputError("--precision",
                       "extended runs record impacts only (not modes or trajectory)");
    }
    const HardWallResult result =
        precision_ == "extended"
            ? run_hard_wall<long double>(chain, spectrum, options, ProgressObserver{{}, &progress})
            : run_recorded(chain, spectrum, options, recorders);
    const auto t2 = std::chrono::steady_clock::now();
    const double spectrum_s = std::chrono::duration<double>(t1 - t0).count();
    const double dynamics_s = std::chrono::duration<double>(t2 - t1).count();

    if (!record_.empty()) {
      const std::filesystem::path dir = record_directory(out_);
      if (want_impacts) {
        write_impacts_csv(dir / "impacts.csv", result.impact_times, result.impact_speeds, chain,
                          velocity_);
      }
      if (want_modes) {
        write_mode_energies_csv(dir / "mode_energies.csv", *recorders.mode_energies);
        write_final_modes_csv(dir / "final_modes.csv", *recorders.final_modes, spectrum);
      }
      if (want_traj)
        write_trajectory_csv(dir / "trajectory.csv", recorders.trajectory->trajectory());
    }

    const double per_impact_mode =
        dynamics_s * 1e9 /
        (static_cast<double>(result.collisions) * static_cast<double>(chain.size()));
    if (json_) {
      nlohmann::json doc = to_json(result);
      doc["chain"] = chain.name;
      doc["velocity"] = velocity_;
      doc["spectrum_solver"] = spectrum.solver;
      doc["precision"] = precision_;
      doc["search"] = options.fast_path ? "fast" : "reference";
      doc["threads"] = omp_get_max_threads();
      // The passes fork only above parallel_blocks blocks of modes (mode_sums.hpp).
      doc["threads_used"] = mode_blocks(0, chain.size()) >= parallel_blocks ? omp_get_max_threads() : 1;
      doc["timing"] = {{"spectrum_s", spectrum_s},
                       {"dynamics_s", dynamics_s},
                       {"ns_per_impact_mode", per_impact_mode},
                       {"passes_per_impact", static_cast<double>(result.passes) /
                                                 static_cast<double>(result.collisions)}};
      doc["peak_memory_mb"] = peak_memory_mb();
      doc["version"] = version;
      doc["units"] = units_json();
      std::puts(doc.dump(2).c_str());
    } else {
      print_summary(chain, spectrum, result, spectrum_s, dynamics_s);
    }
    if (result.stop_reason != StopReason::receded) {
      std::fprintf(
          stderr,
          "warning: stopped (%s) before the interaction was proved over; eta is not final\n",
          to_string(result.stop_reason));
      return 3;
    }
    return 0;
  }

 private:
  CLI::App* app_ = nullptr;
  ChainOptions chain_;
  double velocity_ = 1.0;
  bool json_ = false;
  std::vector<std::string> record_;
  std::string out_ = "out";
  std::string modes_;
  double record_dt_ = 0.0;
  std::size_t max_impacts_ = 0;
  std::string precision_ = "double";
  bool reference_ = false;
  CLI::Option *record_opt_ = nullptr, *out_opt_ = nullptr, *modes_opt_ = nullptr,
              *dt_opt_ = nullptr;

  static HardWallResult run_recorded(const Chain& chain, const Spectrum& spectrum,
                                     const HardWallOptions& options, RecorderSet& recorders) {
    try {
      return run_hard_wall<double>(chain, spectrum, options, recorders);
    } catch (const InputError& e) {  // the trajectory recorder's size guard names its step
      if (e.field() != "record_dt") throw;
      throw InputError("--record-dt", std::string(e.what()).substr(e.field().size() + 2));
    }
  }

  bool wants(const char* name) const {
    return std::find(record_.begin(), record_.end(), name) != record_.end();
  }

  void print_summary(const Chain& chain, const Spectrum& spectrum, const HardWallResult& r,
                     double spectrum_s, double dynamics_s) const {
    fmt::print("hard wall: {}\n", chain.name);
    fmt::print("  n               {}\n", r.n);
    fmt::print("  eta             {:.15f}   K_a/K_b, translational kinetic energy after/before\n",
               r.eta);
    fmt::print("  velocity_ratio  {:.15f}   e = V_after/v_c = sqrt(eta)\n", r.velocity_ratio);
    fmt::print("  collisions      {}   f, impacts of particle 1 (t = 0 included)\n", r.collisions);
    fmt::print("  contact_time    {:.10g} t0   T = t_f - t_1\n", r.contact_time);
    fmt::print("  lambda          {:.6f}   median dt_p / sqrt(m_1/k_1)\n", r.lambda);
    fmt::print("  kappa           {:.6f}   median v_p / v_c\n", r.kappa);
    fmt::print("  energy_error    {:.2e}   |E_end - E_0| / E_0\n", r.energy_error);
    fmt::print("  stop_reason     {}{}\n", to_string(r.stop_reason),
               r.stop_reason == StopReason::receded ? "   proved: no further impact possible" : "");
    fmt::print("  time            spectrum ({}) {:.3f} s, dynamics {:.3f} s\n", spectrum.solver,
               spectrum_s, dynamics_s);
  }
};

}  // namespace

std::unique_ptr<Command> make_hard_command(CLI::App& parent) {
  return std::make_unique<HardCommand>(parent);
}

}  // namespace restitution::cli

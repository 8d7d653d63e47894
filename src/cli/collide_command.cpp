// `restitution collide`: two chains colliding, exact (collide.hpp).
#include <fmt/core.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "chain_options.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "provenance.hpp"
#include "restitution/chain_file.hpp"
#include "restitution/collide.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/io.hpp"
#include "restitution/schema.hpp"
#include "thermal_options.hpp"

namespace restitution::cli {
namespace {

class CollideCommand : public Command {
 public:
  explicit CollideCommand(CLI::App& parent) {
    app_ = parent.add_subcommand(
        "collide",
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
        "they and A's other options make, its first mass at the contact.");
    app_->footer(
        "Examples:\n"
        "  restitution collide --n 100                        A and its mirror image (= a hard "
        "wall)\n"
        "  restitution collide --n 100 --other-n 200 --json   St Venant: e -> n_A / n_B\n"
        "Units: m = a = 1; times in t0. Exit codes as for `hard`.");
    const auto help = [](const char* name) { return option_help(OptionGroup::collide, name); };
    chain_.add_to(*app_);
    const std::string group = "Chain B";
    other_preset_ = app_->add_option("--other-preset", preset_, help("other-preset"))
                        ->check(CLI::IsMember({"homogeneous", "cushioned", "random"}))
                        ->group(group);
    other_n_ = app_->add_option("--other-n", n_, help("other-n"))
                   ->check(unsigned_integer())
                   ->check(CLI::Range(std::size_t{2}, std::size_t{100'000'000}))
                   ->group(group);
    other_k_ =
        app_->add_option("--other-k", k_, help("other-k"))->check(positive_finite())->group(group);
    other_ratio_ = app_->add_option("--other-ratio", ratio_, help("other-ratio"))
                       ->check(number_in(0.0, 1.0, false, true))
                       ->group(group);
    other_seed_ = app_->add_option("--other-seed", seed_, help("other-seed"))
                      ->check(unsigned_integer())
                      ->group(group);
    other_chain_ = app_->add_option("--other-chain", file_, help("other-chain"))
                       ->check(CLI::ExistingFile)
                       ->group(group);
    for (CLI::Option* o : {other_preset_, other_n_, other_k_, other_ratio_, other_seed_})
      other_chain_->excludes(o);
    app_->add_option("--velocity", velocity_, help("velocity") + " (default 1)")
        ->check(number_in(0.0, std::numeric_limits<double>::infinity(), true, false));
    app_->add_option("--other-velocity", other_velocity_, help("other-velocity") + " (default 0)")
        ->check(number_in(0.0, std::numeric_limits<double>::infinity(), true, false));
    app_->add_option("--max-impacts", max_impacts_, help("max-impacts"))->check(unsigned_integer());
    app_->add_flag("--json", json_, "Print one JSON object on stdout instead of the summary");
    app_->add_flag("--jsonl", jsonl_, "Print the JSON object on one line (JSON Lines)");
    app_->add_option("--record", record_, help("record"))
        ->delimiter(',')
        ->check(CLI::IsMember({"impacts", "modes"}));
    out_opt_ = app_->add_option("--out", out_, "Directory for --record files (default out/)");
    app_->add_flag("--force", force_,
                   "Write into --out even if it holds files (they are overwritten)");
    thermal_.add_to(*app_);
  }

  CLI::App* app() const override { return app_; }

  void check() const override {
    chain_.check();
    thermal_.check();
    if (thermal_.sampling() && !record_.empty())
      throw InputError("--record", "applies to one draw, not to --samples (use --out alone)");
    if (out_opt_->count() > 0 && record_.empty() && !thermal_.sampling())
      throw InputError("--out", "needs --record (or --samples)");
    if (!(velocity_ + other_velocity_ > 0))
      throw InputError("--velocity", "the chains must approach: --velocity + --other-velocity > 0");
    const std::string preset = other_preset_->count() ? preset_ : chain_.preset;
    const auto only_for = [&](CLI::Option* opt, const char* wanted) {
      if (opt->count() > 0 && preset != wanted)
        throw InputError(opt->get_name(), std::string("applies only to preset ") + wanted +
                                              " for chain B (got " + preset + ")");
    };
    only_for(other_k_, "homogeneous");
    only_for(other_ratio_, "cushioned");
    only_for(other_seed_, "random");
    if (!chain_.chain_file.empty() && other_chain_->count() == 0 && other_preset_->count() == 0 &&
        (other_n_->count() || other_k_->count() || other_ratio_->count() || other_seed_->count()))
      throw InputError("--other-preset", "is needed for chain B when chain A is a file");
  }

  int run() override {
    check();
    const Chain a = chain_.chain();
    const Chain b = other_chain(a);
    CollideOptions o;
    o.velocity = velocity_;
    o.other_velocity = other_velocity_;
    o.max_impacts = max_impacts_;
    if (thermal_.thermal()) {
      o.temperature = thermal_.temperature;
      o.seed = thermal_.seed;
    }
    if (thermal_.sampling()) {
      const double ma = a.total_mass(), mb = b.total_mass();
      return thermal_.run_samples(
          [&](std::uint64_t seed) {
            CollideOptions one = o;
            one.seed = seed;
            const CollideResult r = collide(a, b, one, chain_.spectrum_solver());
            return ThermalSample{r.eta, r.restitution_coefficient, r.collisions, r.stop_reason};
          },
          a, ma * mb / (ma + mb), velocity_ + other_velocity_, json_, jsonl_, *app_,
          out_opt_->count() ? out_ : std::string(), force_,
          {{"solver", "collide"}, {"other_chain", b.name}});
    }
    RunProgress progress("collide", velocity_ + other_velocity_);
    const Stopwatch clock;
    const CollideResult r = collide(a, b, o, chain_.spectrum_solver(), &progress);
    const double seconds = clock.seconds();
    if (!record_.empty()) {
      const std::filesystem::path dir = record_directory(out_, force_);
      if (wants("impacts")) write_impacts(dir / "impacts.csv", r);
      if (wants("modes")) {
        write_modes(dir / "final_modes_a.csv", r.omega_a, r.mode_energies_a);
        write_modes(dir / "final_modes_b.csv", r.omega_b, r.mode_energies_b);
      }
    }
    if (json_ || jsonl_) {
      nlohmann::json doc = to_json(r);
      doc.update(metadata(a, velocity_, *app_));
      doc["other_chain"] = b.name;
      doc["other_velocity"] = other_velocity_;
      doc.update(thermal_.json());
      doc["timing"] = {{"collide_s", seconds}};
      print_json(doc, jsonl_);
    } else {
      fmt::print("collide: A = {} at v_A = {}, B = {} at v_B = {}{}\n", a.name, velocity_, b.name,
                 other_velocity_,
                 thermal_.thermal() ? fmt::format(" (thermal, T = {})", thermal_.temperature) : "");
      print_summary(r);
      fmt::print("  time: {:.3f} s\n", seconds);
    }
    return exit_code(r.stop_reason);
  }

 private:
  CLI::App* app_ = nullptr;
  ChainOptions chain_;
  ThermalCli thermal_;
  std::string preset_ = "homogeneous", file_;
  std::size_t n_ = 100;
  double k_ = 1.0, ratio_ = 0.2;
  std::uint64_t seed_ = 1;
  double velocity_ = 1.0, other_velocity_ = 0.0;
  std::size_t max_impacts_ = 0;
  bool json_ = false, jsonl_ = false, force_ = false;
  std::vector<std::string> record_;
  std::string out_ = "out";
  CLI::Option *other_preset_ = nullptr, *other_n_ = nullptr, *other_k_ = nullptr,
              *other_ratio_ = nullptr, *other_seed_ = nullptr, *other_chain_ = nullptr,
              *out_opt_ = nullptr;

  bool wants(const char* name) const {
    return std::find(record_.begin(), record_.end(), name) != record_.end();
  }

  // B: its file; else A's preset and parameters with the --other-* given in their place; else
  // A's mirror image, the one chain B that makes the collision symmetric about the contact
  // (B's first mass touches, A's last: conventions.md), so equal to a hard wall for any A.
  Chain other_chain(const Chain& a) const {
    if (other_chain_->count()) return chain_from_file(file_);
    const bool any = other_preset_->count() || other_n_->count() || other_k_->count() ||
                     other_ratio_->count() || other_seed_->count();
    if (!any) return reversed(a);
    const std::string preset = other_preset_->count() ? preset_ : chain_.preset;
    const std::size_t n = other_n_->count() ? n_ : chain_.n;
    try {
      if (preset == "cushioned") return cushioned(n, other_ratio_->count() ? ratio_ : chain_.ratio);
      if (preset == "random")
        return random_chain(n, other_seed_->count() ? seed_ : chain_.seed, chain_.spread,
                            chain_.mass_spread);
      return homogeneous(n, other_k_->count() ? k_ : chain_.k);
    } catch (const InputError& e) {
      throw InputError("--other-" + e.field(), e.message());
    }
  }

  void write_impacts(const std::filesystem::path& path, const CollideResult& r) const {
    files::AtomicFile file(path, {"--out", "CSV file", true, nullptr});
    std::ostream& out = file.out();
    out << provenance_comment();
    out << "p,t_p[t0],dt_p[t0],w_p[a/t0],J_p[m a/t0]\n";
    out.precision(17);
    for (std::size_t p = 0; p < r.impact_times.size(); ++p) {
      out << p + 1 << ',' << r.impact_times[p] << ',';
      if (p + 1 < r.impact_times.size()) {
        out << r.impact_times[p + 1] - r.impact_times[p];
      } else {
        out << "nan";
      }
      out << ',' << r.impact_speeds[p] << ',' << r.impact_impulses[p] << '\n';
    }
    file.commit();
  }

  static void write_modes(const std::filesystem::path& path, const std::vector<double>& omega,
                          const std::vector<double>& energy) {
    files::AtomicFile file(path, {"--out", "CSV file", true, nullptr});
    std::ostream& out = file.out();
    out << provenance_comment();
    out << "j,omega_j[1/t0],E_j[m a^2/t0^2]\n";
    out.precision(17);
    for (std::size_t j = 0; j < energy.size(); ++j)
      out << j + 1 << ',' << omega[j] << ',' << energy[j] << '\n';
    file.commit();
  }
};

}  // namespace

std::unique_ptr<Command> make_collide_command(CLI::App& parent) {
  return std::make_unique<CollideCommand>(parent);
}

}  // namespace restitution::cli

// `restitution soft`: a soft wall, exactly (soft_wall.hpp), beside the perturbation theory of
// paper Sec. V (perturbation.hpp); the front end of the `soft` solver (src/run/soft.cpp).
#include <limits>

#include "chain_options.hpp"
#include "commands.hpp"
#include "restitution/errors.hpp"
#include "restitution/points.hpp"
#include "restitution/schema.hpp"
#include "restitution/soft_wall.hpp"
#include "solver_command.hpp"
#include "thermal_options.hpp"

namespace restitution::cli {
namespace {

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
    if (scan_opt_->count() == 0 || !(json_ || jsonl_)) {
      parsed_point(solver("soft"), *app_);
      return;
    }
    // --json refused where the subcommand always refused it: after the options' combinations,
    // before the scan's text and the chain are read (what the point refuses after that).
    try {
      parsed_point(solver("soft"), *app_);
    } catch (const InputError& e) {
      if (!read_after_json(e.field())) throw;
    }
    throw InputError(json_ ? "json" : "jsonl", "conflicts with --zeta-scan (which writes CSV)");
  }

  int run() override {
    if (scan_opt_->count() > 0 && (json_ || jsonl_))
      check();  // (the refusal the point cannot make)
    return run_point_command(solver("soft"), *app_, json_ || jsonl_, jsonl_);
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

  // With --zeta-scan, the point's refusals that come from reading the scan's text (not the
  // thermal one, which refuses any scan) or the chain's options.
  bool read_after_json(const std::string& field) const {
    if (field == "zeta-scan") return !thermal_.thermal();
    for (const char* chain :
         {"preset", "n", "k", "ratio", "seed", "spread", "mass-spread", "solver"})
      if (field == chain) return true;
    return false;
  }
};

}  // namespace

std::unique_ptr<Command> make_soft_command(CLI::App& parent) {
  return std::make_unique<SoftCommand>(parent);
}

}  // namespace restitution::cli

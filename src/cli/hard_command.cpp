// `restitution hard`: a chain hitting a hard wall, exact normal-mode dynamics (hard_wall.hpp);
// the front end of the `hard` solver (src/run/hard.cpp).
#include <limits>

#include "chain_options.hpp"
#include "commands.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/points.hpp"
#include "restitution/schema.hpp"
#include "solver_command.hpp"
#include "thermal_options.hpp"

namespace restitution::cli {

namespace {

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

  void check() const override { parsed_point(solver("hard"), *app_); }

  int run() override { return run_point_command(solver("hard"), *app_, json_ || jsonl_, jsonl_); }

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

  ThermalCli thermal_;
};

}  // namespace

std::unique_ptr<Command> make_hard_command(CLI::App& parent) {
  return std::make_unique<HardCommand>(parent);
}

}  // namespace restitution::cli

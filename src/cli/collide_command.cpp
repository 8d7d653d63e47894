// `restitution collide`: two chains colliding, exact (collide.hpp); the front end of the
// `collide` solver (src/run/collide.cpp).
#include <limits>

#include "chain_options.hpp"
#include "commands.hpp"
#include "restitution/points.hpp"
#include "restitution/schema.hpp"
#include "solver_command.hpp"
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
    app_->add_option("--out", out_, "Directory for --record files (default out/)");
    app_->add_flag("--force", force_,
                   "Write into --out even if it holds files (they are overwritten)");
    thermal_.add_to(*app_);
  }

  CLI::App* app() const override { return app_; }

  void check() const override { parsed_point(solver("collide"), *app_); }

  int run() override {
    return run_point_command(solver("collide"), *app_, json_ || jsonl_, jsonl_);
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
              *other_ratio_ = nullptr, *other_seed_ = nullptr, *other_chain_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> make_collide_command(CLI::App& parent) {
  return std::make_unique<CollideCommand>(parent);
}

}  // namespace restitution::cli

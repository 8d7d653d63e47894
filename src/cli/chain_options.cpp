#include "chain_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "restitution/chain_file.hpp"
#include "restitution/errors.hpp"
#include "restitution/schema.hpp"
#include "restitution/threads.hpp"

namespace restitution::cli {

CLI::Validator number_in(double lo, double hi, bool lo_closed, bool hi_closed) {
  std::string range = std::string(lo_closed ? "[" : "(") + CLI::detail::to_string(lo) + ", " +
                      (std::isinf(hi) ? std::string("inf") : CLI::detail::to_string(hi)) +
                      (hi_closed ? "]" : ")");
  if (lo == 0.0 && std::isinf(hi)) range = lo_closed ? "finite, >= 0" : "positive and finite";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double x = 0.0;
        std::size_t used = 0;
        try {
          x = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (text.size() > 40) text = text.substr(0, 40) + "...";  // (the message, not the value)
        const bool ok = used == text.size() && std::isfinite(x) && (lo_closed ? x >= lo : x > lo) &&
                        (hi_closed ? x <= hi : x < hi);
        const std::string want = range.front() == 'p'   ? "a positive finite number"
                                 : range.front() == 'f' ? "a finite number >= 0"
                                                        : "a number in " + range;
        const std::string shown = text.size() > 40 ? text.substr(0, 40) + "..." : text;
        return ok ? std::string() : "must be " + want + ", got '" + shown + "'";
      },
      "", "NUMBER");
}

CLI::Validator unsigned_integer(std::uint64_t max) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 &&
                            text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        const unsigned long long x = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
        if (digits && errno == 0 && x <= max) return std::string();
        const std::string shown = text.size() > 40 ? text.substr(0, 40) + "..." : text;
        return "must be a whole number from 0 to " + std::to_string(max) + ", got '" + shown + "'";
      },
      "", "INT");
}

std::string preset_flag(const CLI::App& command, const std::string& field) {
  const bool other = field.rfind("other_", 0) == 0;
  const std::string what = other ? field.substr(6) : field;
  if (what != "springs" && what != "masses") return {};
  const auto given = [&](const char* flag) {
    const CLI::Option* o = command.get_option_no_throw(flag);
    return o != nullptr && o->count() > 0;
  };
  std::string preset = "homogeneous";
  if (given("--preset")) preset = command.get_option("--preset")->as<std::string>();
  // Chain B is A's mirror image unless an --other-* option builds it (src/run/collide.cpp).
  bool built = false;
  if (other) {
    if (given("--other-chain")) return {};
    built = given("--other-preset") || given("--other-n") || given("--other-k") ||
            given("--other-ratio") || given("--other-seed");
    if (given("--other-preset")) preset = command.get_option("--other-preset")->as<std::string>();
  }
  if (given("--chain") && !built) return {};
  const auto own = [&](const char* flag, const char* other_flag) {
    return std::string(built && given(other_flag) ? other_flag : flag);
  };
  if (what == "masses") return preset == "random" ? "--mass-spread" : "";
  if (preset == "cushioned") return own("--ratio", "--other-ratio");
  if (preset == "random") return "--spread";
  return own("--k", "--other-k");
}

void ChainOptions::add_to(CLI::App& app) {
  const std::string group = "Chain";
  const auto help = [](const char* name) { return option_help(OptionGroup::chain, name); };
  preset_opt = app.add_option("--preset", preset, help("preset"))
                   ->check(CLI::IsMember({"homogeneous", "cushioned", "random"}))
                   ->default_str("homogeneous")
                   ->group(group);
  n_opt = app.add_option("--n", n, help("n") + " (default 100)")
              ->check(unsigned_integer())
              ->check(CLI::Range(std::size_t{2}, std::size_t{100'000'000}))
              ->group(group);
  k_opt =
      app.add_option("--k", k, help("k") + " (default 1)")->check(positive_finite())->group(group);
  ratio_opt = app.add_option("--ratio", ratio, help("ratio") + " (default 0.2)")
                  ->check(number_in(0.0, 1.0, false, true))
                  ->group(group);
  seed_opt = app.add_option("--seed", seed, help("seed") + " (default 1)")
                 ->check(unsigned_integer())
                 ->group(group);
  spread_opt = app.add_option("--spread", spread, help("spread") + " (default 0.5)")
                   ->check(number_in(0.0, 1.0, true, false))
                   ->group(group);
  mass_spread_opt =
      app.add_option("--mass-spread", mass_spread, help("mass-spread") + " (default 0)")
          ->check(number_in(0.0, 1.0, true, false))
          ->group(group);
  CLI::Option* file =
      app.add_option("--chain", chain_file, help("chain"))->check(CLI::ExistingFile)->group(group);
  for (CLI::Option* o :
       {preset_opt, n_opt, k_opt, ratio_opt, seed_opt, spread_opt, mass_spread_opt}) {
    file->excludes(o);
  }
  // Also accepted before the subcommand (main.cpp).
  app.add_option_function<int>(
         "--threads", [](const int& t) { set_max_threads(t); }, help("threads"))
      ->check(CLI::Range(0, 1024))
      ->group("Run");
  app.add_option("--solver", solver, help("solver"))
      ->check(CLI::IsMember(enum_names<SpectrumSolver>()))
      ->default_str("auto")
      ->group(group);
}

void ChainOptions::check() const {
  spectrum_solver();
  if (!chain_file.empty()) return;
  auto only_for = [&](CLI::Option* opt, const char* wanted) {
    if (opt->count() > 0 && preset != wanted) {
      throw InputError(opt->get_name(), std::string("applies only to --preset ") + wanted +
                                            " (got --preset " + preset + ")");
    }
  };
  only_for(k_opt, "homogeneous");
  only_for(ratio_opt, "cushioned");
  only_for(seed_opt, "random");
  only_for(spread_opt, "random");
  only_for(mass_spread_opt, "random");
}

Chain ChainOptions::chain() const {
  check();
  if (!chain_file.empty()) return chain_from_file(chain_file);
  try {
    if (preset == "cushioned") return cushioned(n, ratio);
    if (preset == "random") return random_chain(n, seed, spread, mass_spread);
    return homogeneous(n, k);
  } catch (const InputError& e) {  // the presets name their parameters; the CLI names flags
    std::string flag = e.field() == "mass_spread" ? "mass-spread" : e.field();
    throw InputError("--" + flag, e.message());
  }
}

SpectrumSolver ChainOptions::spectrum_solver() const {
  return from_string<SpectrumSolver>(solver, "--solver");
}

}  // namespace restitution::cli

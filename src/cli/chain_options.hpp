#pragma once
// The chain options shared by every subcommand: a preset or a chain file, and the spectrum solver.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <limits>
#include <string>

#include "restitution/chain.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::cli {

// A number with lo < x < hi (or <= where closed), finite; one readable line when not.
CLI::Validator number_in(double lo, double hi, bool lo_closed, bool hi_closed);
// A whole number 0 <= x <= max, digits only: CLI11 would read "-1" into an unsigned type as
// 2^64 - 1.
CLI::Validator unsigned_integer(std::uint64_t max = std::numeric_limits<std::uint64_t>::max());
inline CLI::Validator positive_finite() {
  return number_in(0.0, std::numeric_limits<double>::infinity(), false, false);
}

// The preset parameter that made a chain's springs or masses, for an error the library reports on
// the chain as a whole ("springs", "masses"; "other_springs", "other_masses" for collide's chain
// B), read from the command's parsed options: "--k", "--ratio", "--spread", "--mass-spread" or
// their --other-* forms. Empty for any other field, and for a chain from a file, where the
// field is the file's own key.
std::string preset_flag(const CLI::App& command, const std::string& field);

struct ChainOptions {
  std::string preset = "homogeneous";  // homogeneous | cushioned | random
  std::size_t n = 100;
  double k = 1.0;            // homogeneous spring constant
  double ratio = 0.2;        // cushioned k_w / k_s
  std::uint64_t seed = 1;    // random
  double spread = 0.5;       // random springs 1 +- spread
  double mass_spread = 0.0;  // random masses 1 +- mass_spread
  std::string chain_file;
  std::string solver = "auto";  // auto | closed-form | general

  CLI::Option* preset_opt = nullptr;
  CLI::Option* n_opt = nullptr;
  CLI::Option* k_opt = nullptr;
  CLI::Option* ratio_opt = nullptr;
  CLI::Option* seed_opt = nullptr;
  CLI::Option* spread_opt = nullptr;
  CLI::Option* mass_spread_opt = nullptr;

  void add_to(CLI::App& app);
  void check() const;   // the options' combinations, without building the chain
  Chain chain() const;  // throws InputError naming the flag
  SpectrumSolver spectrum_solver() const;
};

}  // namespace restitution::cli

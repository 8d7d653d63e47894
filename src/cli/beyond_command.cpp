// `restitution beyond`: the page beyond the paper (conventions.md, "Beyond the paper"): e against
// n1/n2 for two chains with St Venant's line, eta histograms of thermal chains at three
// temperatures with P(eta > 1), and eta(v) for each MD bond. Data into --out/data/*.json, a
// summary into --out/beyond.md, the figures drawn by scripts/plot_beyond.py.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output.hpp"
#include "plotting.hpp"
#include "progress.hpp"
#include "provenance.hpp"
#include "restitution/collide.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/md.hpp"
#include "restitution/stats.hpp"
#include "restitution/thermal.hpp"

namespace restitution::cli {
namespace {

namespace fs = std::filesystem;

// A file of the record directory: whole or absent, every write checked (files.hpp).
void write_json(const fs::path& path, const nlohmann::json& doc) {
  files::write_file(path, doc.dump(1) + '\n', {"--out", "file", true, nullptr});
}

class BeyondCommand : public Command {
 public:
  explicit BeyondCommand(CLI::App& parent) {
    app_ = parent.add_subcommand(
        "beyond",
        "Beyond the paper, measured: two chains colliding (e against n_A / n_B, St Venant's\n"
        "e = n_A / n_B), thermal chains on a hard wall (eta histograms at T = 0.01, 0.1 and 1\n"
        "m v_c^2, P(eta > 1), Tasaki's ratio), and eta(v) for each MD bond. Writes into --out:\n"
        "beyond.md (the numbers), data/*.json, two_chains/thermal/bonds .png, .svg, .pdf.");
    app_->footer(
        "Examples:\n"
        "  restitution beyond --out beyond            the full page (~1 minute on 2 cores)\n"
        "  restitution beyond --quick --out q         smaller sizes and fewer draws (~10 s)");
    app_->add_option("--out", out_, "Directory for the results (default beyond/)");
    app_->add_flag("--force", force_,
                   "Write into --out even if it holds files (they are overwritten)");
    app_->add_flag("--quick", quick_, "Smaller chains, fewer draws and speeds");
    app_->add_flag("--no-figures", no_figures_, "Data and beyond.md only");
  }

  CLI::App* app() const override { return app_; }
  void check() const override {}

  int run() override {
    const fs::path dir = record_directory(out_, force_);
    fs::create_directories(dir / "data");
    const Stopwatch clock;
    ProgressLine line("beyond");
    std::string page = "# Beyond the paper\n\n" + provenance_comment() + "\n";
    page += "Made by `build/restitution beyond" + std::string(quick_ ? " --quick" : "") +
            " --out " + out_ + "`; definitions in conventions.md (\"Beyond the paper\").\n\n";

    // Two chains.
    line.update(0.0, "two chains");
    const std::vector<std::size_t> sizes =
        quick_ ? std::vector<std::size_t>{20, 40} : std::vector<std::size_t>{20, 40, 80, 160};
    nlohmann::json two = {{"by_n1", nlohmann::json::object()}};
    page += "## Two homogeneous chains (exact): e against n_A / n_B\n\n";
    page +=
        "| n_A | n_B | n_A / n_B | e | collisions | contact time (t0) "
        "|\n|---|---|---|---|---|---|\n";
    for (const std::size_t n1 : sizes) {
      nlohmann::json rows = nlohmann::json::array();
      for (const std::size_t ratio : {1, 2, 3, 4, 5}) {
        const CollideResult r = collide(homogeneous(n1), homogeneous(ratio * n1));
        if (!is_final(r.stop_reason)) not_final_.push_back("collide n1 " + std::to_string(n1));
        rows.push_back({{"n1", n1},
                        {"n2", ratio * n1},
                        {"n1_over_n2", 1.0 / static_cast<double>(ratio)},
                        {"restitution_coefficient", r.restitution_coefficient},
                        {"collisions", r.collisions},
                        {"contact_time", r.contact_time}});
        page += fmt::format("| {} | {} | 1/{} | {:.6f} | {} | {:.3f} |\n", n1, ratio * n1, ratio,
                            r.restitution_coefficient, r.collisions, r.contact_time);
      }
      two["by_n1"][std::to_string(n1)] = rows;
    }
    write_json(dir / "data" / "two_chains.json", two);

    // Thermal chains.
    const std::size_t draws = quick_ ? 200 : 4000;
    const Chain chain = homogeneous(20);
    const Spectrum s = spectrum(chain);
    const HardWallResult cold = hard_wall(chain, s);
    nlohmann::json thermal = {
        {"chain", chain.name}, {"cold_eta", cold.eta}, {"temperatures", nlohmann::json::array()}};
    page += fmt::format(
        "\n## Thermal {} on a hard wall ({} draws each; cold eta = {:.9f})\n\n"
        "| T (m v_c^2) | eta mean | eta std | 5 % | 50 % | 95 % | P(eta > 1) | Tasaki ratio |\n"
        "|---|---|---|---|---|---|---|---|\n",
        chain.name, draws, cold.eta);
    // The tail of s = (e - 1) / sqrt(T / (M v_c^2)), Tasaki's variable: its upper quantiles
    // settle as the draws grow, its sample maximum (the Tasaki ratio) keeps growing.
    std::string tails = fmt::format(
        "\nThe tail of s = (e - 1) / sqrt(T / (M v_c^2)) over the first N draws: the quantiles "
        "converge, the sample maximum (Tasaki ratio) grows with N.\n\n"
        "| T (m v_c^2) | N | s 95 % | s 99 % | P(s > 0) | max s |\n|---|---|---|---|---|---|\n");
    for (const double t : {0.01, 0.1, 1.0}) {
      line.update(0.3, "thermal T = " + format_number(t));
      std::vector<double> eta, e;
      for (std::size_t i = 0; i < draws; ++i) {
        if (interrupted()) return exit_code(StopReason::interrupted, "beyond");
        const HardWallResult r = hard_wall_thermal(chain, s, 1.0, t, 1 + i);
        if (!is_final(r.stop_reason)) not_final_.push_back("thermal T " + format_number(t));
        eta.push_back(r.eta);
        e.push_back(r.velocity_ratio);
      }
      const ThermalSummary sum = summarize_thermal(eta, e, t, chain.total_mass(), 1.0);
      thermal["temperatures"].push_back({{"temperature", t},
                                         {"eta", eta},
                                         {"eta_mean", sum.eta_mean},
                                         {"eta_std", sum.eta_std},
                                         {"p_eta_above_1", sum.p_eta_above_1},
                                         {"tasaki_ratio", sum.tasaki_ratio}});
      page += fmt::format("| {} | {:.6f} | {:.6f} | {:.6f} | {:.6f} | {:.6f} | {:.4f} | {:.3f} |\n",
                          t, sum.eta_mean, sum.eta_std, sum.eta_quantiles[0], sum.eta_quantiles[2],
                          sum.eta_quantiles[4], sum.p_eta_above_1, sum.tasaki_ratio);
      const double unit = std::sqrt(t / chain.total_mass());
      nlohmann::json by_draws = nlohmann::json::array();
      for (std::size_t count = draws / 8; count <= draws; count *= 2) {
        std::vector<double> scaled;
        for (std::size_t i = 0; i < count; ++i) scaled.push_back((e[i] - 1) / unit);
        const double above = static_cast<double>(std::count_if(scaled.begin(), scaled.end(),
                                                               [](double x) { return x > 0; })) /
                             static_cast<double>(count);
        const double most = *std::max_element(scaled.begin(), scaled.end());
        tails += fmt::format("| {} | {} | {:.3f} | {:.3f} | {:.4f} | {:.3f} |\n", t, count,
                             quantile(scaled, 0.95), quantile(scaled, 0.99), above, most);
        by_draws.push_back({{"draws", count},
                            {"s_q95", quantile(scaled, 0.95)},
                            {"s_q99", quantile(scaled, 0.99)},
                            {"p_s_above_0", above},
                            {"max_s", most}});
      }
      thermal["temperatures"].back()["tail_by_draws"] = by_draws;
    }
    page += tails;
    write_json(dir / "data" / "thermal.json", thermal);

    // Bonds.
    // Quarter decades from 0.01 to 1 (the table's columns among them), then up to 2.
    std::vector<double> grid;
    for (int q = 0; q <= 8; q += quick_ ? 4 : 1) grid.push_back(0.01 * std::pow(10.0, q / 4.0));
    grid.push_back(std::sqrt(2.0));
    grid.push_back(2.0);
    nlohmann::json bonds = {
        {"chain", chain.name}, {"harmonic_eta", cold.eta}, {"bonds", nlohmann::json::array()}};
    page += fmt::format(
        "\n## eta(v) for each bond: {} (MD, yoshida4, default step), hard wall\n\n"
        "| bond | v = 0.01 | v = 0.1 | v = 1 | v = 2 | stop reasons |\n|---|---|---|---|---|---|\n",
        chain.name);
    struct Bond {
      BondKind kind;
      const char* label;
      double alpha, beta, toda_b;
    };
    for (const Bond& b : {Bond{BondKind::harmonic, "harmonic", 0, 0, 0},
                          Bond{BondKind::fpu_alpha, "fpu-alpha, alpha = -0.25", -0.25, 0, 0},
                          Bond{BondKind::fpu_beta, "fpu-beta, beta = 1", 0, 1.0, 0},
                          Bond{BondKind::toda, "toda, b = 1", 0, 0, 1.0},
                          Bond{BondKind::lennard_jones, "lennard-jones, eps = k a^2 / 72", 0, 0, 0},
                          Bond{BondKind::hertz, "hertz, k_H = 1", 0, 0, 0}}) {
      line.update(0.7, std::string("bond ") + to_string(b.kind));
      std::vector<double> v, eta;
      std::vector<std::string> stops;
      for (const double speed : grid) {
        if (interrupted()) return exit_code(StopReason::interrupted, "beyond");
        MdOptions o;
        o.integrator = Integrator::yoshida4;
        o.bond = b.kind;
        o.alpha = b.alpha;
        o.beta = b.beta;
        o.toda_b = b.toda_b;
        o.velocity = speed;
        const MdResult r = md(chain, o);
        v.push_back(o.velocity);
        eta.push_back(r.eta);
        stops.push_back(to_string(r.stop_reason));
        if (!is_final(r.stop_reason))
          not_final_.push_back(std::string("md ") + b.label + " v " + format_number(o.velocity));
      }
      const auto at = [&](double speed) {
        std::size_t best = 0;
        for (std::size_t i = 0; i < v.size(); ++i)
          if (std::abs(std::log(v[i] / speed)) < std::abs(std::log(v[best] / speed))) best = i;
        return fmt::format("{:.6f}", eta[best]);
      };
      std::string reasons;
      for (const std::string& r : stops)
        if (reasons.find(r) == std::string::npos) reasons += (reasons.empty() ? "" : ", ") + r;
      page += fmt::format("| {} | {} | {} | {} | {} | {} |\n", b.label, at(0.01), at(0.1), at(1.0),
                          at(2.0), reasons);
      bonds["bonds"].push_back({{"bond", to_string(b.kind)},
                                {"label", b.label},
                                {"velocity", v},
                                {"eta", eta},
                                {"stop_reason", stops}});
    }
    write_json(dir / "data" / "bonds.json", bonds);
    files::write_file(dir / "beyond.md", page, {"--out", "file", true, nullptr});
    line.update(1.0, "figures");
    std::printf("beyond: wrote %s (%.0f s)\n", (dir / "beyond.md").c_str(), clock.seconds());
    for (const std::string& run : not_final_)
      std::fprintf(stderr, "warning: not final: %s\n", run.c_str());
    if (!no_figures_ && !run_script("plot_beyond.py", {"page", dir.string()})) return 1;
    return not_final_.empty() ? 0 : 3;
  }

 private:
  CLI::App* app_ = nullptr;
  std::string out_ = "beyond";
  bool force_ = false, quick_ = false, no_figures_ = false;
  std::vector<std::string> not_final_;
};

}  // namespace

std::unique_ptr<Command> make_beyond_command(CLI::App& parent) {
  return std::make_unique<BeyondCommand>(parent);
}

}  // namespace restitution::cli

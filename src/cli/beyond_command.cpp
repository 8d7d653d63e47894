// `restitution beyond`: the page beyond the paper (conventions.md, "Beyond the paper"): e against
// n1/n2 for two chains with St Venant's line, eta histograms of thermal chains at three
// temperatures with P(eta > 1), and eta(v) for each MD bond, computed by src/reproduce/beyond.cpp.
// Here: the options, the files (data into --out/data/*.json, the page into --out/beyond.md), the
// figures drawn by scripts/plot_beyond.py, and the exit code.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output.hpp"
#include "plotting.hpp"
#include "progress.hpp"
#include "provenance.hpp"
#include "reproduce/beyond.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"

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

    BeyondSettings settings;
    settings.quick = quick_;
    settings.stop_requested = [] { return interrupted(); };
    settings.progress = [&](double done, const std::string& what) { line.update(done, what); };
    // Each section's data is written as soon as it is done, so a stopped run keeps them.
    const auto keep = [&](const char* name, BeyondSection section) {
      write_json(dir / "data" / (std::string(name) + ".json"), section.data);
      page += section.markdown;
      not_final_.insert(not_final_.end(), section.not_final.begin(), section.not_final.end());
    };
    try {
      keep("two_chains", beyond_two_chains(settings));
      const BeyondChain reference = beyond_chain();
      keep("thermal", beyond_thermal(settings, reference));
      keep("bonds", beyond_bonds(settings, reference));
    } catch (const Interrupted&) {
      return exit_code(StopReason::interrupted, "beyond");
    }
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

// `restitution reproduce`: the paper's claims table and figures (reproduce.hpp), written into
// --out, the figures drawn by scripts/plot_figures.py with the Python that CMake found.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output.hpp"
#include "paths.hpp"
#include "plotting.hpp"
#include "progress.hpp"
#include "reproduce/reproduce.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"

namespace restitution::cli {
namespace {

namespace fs = std::filesystem;

// A file of the record directory (record_directory() refused a directory holding files unless
// --force): whole or absent, every write checked (files.hpp).
void write_file(const fs::path& path, const std::string& text) {
  files::write_file(path, text, {"--out", "file", true, nullptr});
}

class ReproduceCommand : public Command {
 public:
  explicit ReproduceCommand(CLI::App& parent) {
    app_ = parent.add_subcommand(
        "reproduce",
        "Reproduce the paper: measure every quantitative claim again and draw its eleven figures\n"
        "(plus 1 - eta against wall stiffness for the soft wall). Writes into --out: claims.md\n"
        "and claims.json (paper value, measured value, the check and its verdict, the command\n"
        "that measures it), data/figNN.json, figNN.png (300 dpi), .svg and .pdf.");
    app_->footer(
        "Examples:\n"
        "  restitution reproduce                    the full run (~1 minute on 2 cores), into "
        "out/\n"
        "  restitution reproduce --quick --out q    smaller sweeps and largest n (~45 s), the "
        "same verdicts\n"
        "  restitution reproduce --stages md,soft   only these stages (claims and data)\n"
        "  restitution reproduce --rejudge out/claims.json   every status, margin and "
        "sensitivity again from its check\n"
        "Exit codes: 0 done, 2 bad input, 3 a run did not reach a final result, 1 the figures "
        "could not\nbe drawn (claims and data are still written).\nThe figures need Python with "
        "numpy and matplotlib (" +
        std::string(python_executable) + "; override with RESTITUTION_PYTHON).");
    app_->add_option("--out", out_, "Directory for the results (default out/)");
    app_->add_flag("--force", force_,
                   "Write into --out even if it holds files (they are overwritten)");
    app_->add_flag(
        "--quick", quick_,
        "Smaller sweeps and largest sizes (n = 10^4 instead of 10^5 for the plateau rows); the "
        "verdicts do not depend on it");
    app_->add_flag("--no-figures", no_figures_, "Write claims and data only, do not run Python");
    app_->add_option(
            "--stages", stages_,
            "Run only these stages (comma-separated; implies --no-figures): " +
                [] {
                  std::string keys;
                  for (const std::string& k : reproduce_stages())
                    keys += (keys.empty() ? "" : ", ") + k;
                  return keys;
                }())
        ->delimiter(',')
        ->check(CLI::IsMember(reproduce_stages()));
    app_->add_option("--rejudge", rejudge_,
                     "Read a claims.json, recompute every status from its measured value and "
                     "check, print the rows as JSON and exit (no run)");
  }

  CLI::App* app() const override { return app_; }

  void check() const override {}

  int run() override {
    if (!rejudge_.empty()) {
      nlohmann::json rows = files::parse_json(
          files::read_input(rejudge_, "--rejudge", files::claims_limit), "--rejudge");
      try {
        rows = rejudge(rows);
      } catch (const std::exception& e) {
        throw InputError("--rejudge", rejudge_ + ": " + e.what());
      }
      std::printf("%s\n", rows.dump(2).c_str());
      return 0;
    }
    const fs::path dir = record_directory(out_, force_);
    record_directory((dir / "data").string(), true);
    const bool tty = isatty(STDERR_FILENO) == 1;
    const auto start = std::chrono::steady_clock::now();
    ReproduceSettings settings;
    settings.quick = quick_;
    settings.data_dirs = {fs::path(data_source_dir), fs::path(scripts_installed_dir)};
    settings.stages = stages_;
    settings.progress = [&](const std::string& stage, int done, int total) {
      if (!tty) return;
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "\r\033[K[%d/%d] %s, %.0f s elapsed", done, total, stage.c_str(), s);
      if (done == total) std::fputs("\n", stderr);
      std::fflush(stderr);
    };
    // Everything is written after each stage (and again at the end), so a stopped run keeps
    // the stages it finished; claims.md says when it is partial.
    const auto write_all = [&](const Reproduction& r, int done, int total) {
      for (const auto& [name, data] : r.figures)
        write_file(dir / "data" / (name + ".json"), data.dump() + "\n");
      write_file(dir / "claims.json", r.claims.dump(2) + "\n");
      write_file(dir / "claims.md", claims_markdown(r.claims, quick_,
                                                    done < total ? std::to_string(done) + " of " +
                                                                       std::to_string(total)
                                                                 : std::string()));
    };
    struct StopOnSignal : Observer {
      bool keep_going(const State&) override { return !interrupted(); }
    } stop_on_signal;
    settings.observer = &stop_on_signal;
    const Reproduction result = [&] {
      try {
        return reproduce(settings, write_all);
      } catch (const Interrupted&) {
        std::fprintf(stderr, "interrupted: %s holds the stages finished before the signal\n",
                     (dir / "claims.md").c_str());
        throw;
      }
    }();
    std::printf("%s; wrote %s\n", tally_line(result.claims).c_str(), (dir / "claims.md").c_str());
    for (const std::string& run : result.not_final)
      std::fprintf(stderr, "warning: not final: %s (the claims resting on it are not proved)\n",
                   run.c_str());
    const int status_of_runs = result.not_final.empty() ? 0 : 3;
    if (no_figures_ || !stages_.empty()) return status_of_runs;
    if (!run_script("plot_figures.py", {dir.string()})) {
      std::fprintf(stderr, "claims and data are in %s\n", dir.c_str());
      return 1;
    }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("figures: %s/fig01.png .. fig11.png, soft_wall_crossover.png (%.0f s in all)\n",
                dir.c_str(), s);
    return status_of_runs;
  }

 private:
  CLI::App* app_ = nullptr;
  bool force_ = false;
  std::string out_ = "out", rejudge_;
  std::vector<std::string> stages_;
  bool quick_ = false, no_figures_ = false;
};

}  // namespace

std::unique_ptr<Command> make_reproduce_command(CLI::App& parent) {
  return std::make_unique<ReproduceCommand>(parent);
}

}  // namespace restitution::cli

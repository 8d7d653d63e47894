// `restitution spectrum`: the normal modes that the solvers use (spectrum.hpp, wall_modes.hpp).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "chain_options.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "provenance.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/version.hpp"

namespace restitution::cli {
namespace {

class SpectrumCommand : public Command {
 public:
  explicit SpectrumCommand(CLI::App& parent) {
    app_ = parent.add_subcommand(
        "spectrum",
        "The normal modes of a chain: frequencies omega_j (ascending; omega_1 = 0 is the c.m.\n"
        "mode) and the first components g_j of the normalised mass-weighted eigenvectors, the\n"
        "two things the hard-wall mapping needs. With --zeta, the modes with particle 1 on a wall\n"
        "spring zeta (the harmonic well of paper Sec. V).");
    app_->footer(
        "Examples:\n"
        "  restitution spectrum --n 2000 --solver general --out modes.csv\n"
        "  restitution spectrum --preset cushioned --n 33 --json\n"
        "Units: omega in 1/t0; g dimensionless.");
    chain_.add_to(*app_);
    zeta_opt_ =
        app_->add_option("--zeta", zeta_, "Wall spring on particle 1, m/t0^2 (the modes of K')")
            ->check(positive_finite());
    app_->add_flag("--force", force_, "Replace the --out file if it exists");
    app_->add_flag("--json", json_, "Print one JSON object (omega, g arrays) on stdout");
    out_opt_ =
        app_->add_option("--out", out_, "Write the modes to this CSV file: j, omega_j[1/t0], g_j");
  }

  CLI::App* app() const override { return app_; }

  void check() const override {
    if (!json_ && out_opt_->count() == 0)
      throw InputError("--out", "give --out FILE.csv or --json");
    if (zeta_opt_->count() > 0 && chain_.solver == "closed-form") {
      throw InputError("--solver", "the wall spectrum has no closed form; use general or lapack");
    }
    chain_.check();
  }

  int run() override {
    check();
    const Chain chain = chain_.chain();
    if (chain_.spectrum_solver() == SpectrumSolver::closed_form && !chain.homogeneous()) {
      throw InputError("--solver",
                       "closed-form needs a homogeneous chain (equal masses and springs)");
    }
    const files::OutputRule rule{"--out", "spectrum CSV", force_, nullptr};
    if (out_opt_->count() > 0) {  // refused before the work, not after it
      const std::filesystem::path parent = std::filesystem::path(out_).parent_path();
      if (!parent.empty()) record_directory(parent.string(), true);  // a file's folder
      files::check_output(out_, rule);
    }
    const auto t0 = std::chrono::steady_clock::now();
    SpectrumProgressLine line;
    const Spectrum s = zeta_opt_->count() > 0
                           ? wall_spectrum(chain, zeta_, chain_.spectrum_solver(), line.callback())
                           : spectrum(chain, chain_.spectrum_solver(), line.callback());
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (out_opt_->count() > 0) {
      files::AtomicFile file(out_, rule);
      std::ostream& out = file.out();
      out.precision(17);
      out << "j,omega_j[1/t0],g_j\n";
      for (std::size_t j = 0; j < s.size(); ++j)
        out << j + 1 << ',' << s.omega[j] << ',' << s.g[j] << '\n';
      file.commit();
    }
    if (json_) {
      nlohmann::json doc = {
          {"n", chain.size()},
          {"chain", chain.name},
          {"solver", s.solver},
          {"wall_zeta", zeta_opt_->count() > 0 ? nlohmann::json(zeta_) : nlohmann::json(nullptr)},
          {"completeness_error", s.completeness_error},
          {"long_double_weights", s.long_double_weights},
          {"twisted_weights", s.twisted_weights},
          {"omega", s.omega},
          {"g", s.g},
          {"timing", {{"spectrum_s", seconds}}},
          {"peak_memory_mb", peak_memory_mb()},
          {"version", version},
          {"units", units_json()},
          {"schema_version", json_schema_version},
          {"params", params_json(*app_)},
          {"provenance", provenance_json()}};
      std::puts(doc.dump().c_str());
    } else {
      std::fprintf(stderr, "spectrum: %zu modes (%s) in %.3f s -> %s\n", s.size(), s.solver.c_str(),
                   seconds, out_.c_str());
    }
    return 0;
  }

 private:
  CLI::App* app_ = nullptr;
  ChainOptions chain_;
  double zeta_ = 0;
  bool json_ = false, force_ = false;
  std::string out_;
  CLI::Option *zeta_opt_ = nullptr, *out_opt_ = nullptr;
};

}  // namespace

std::unique_ptr<Command> make_spectrum_command(CLI::App& parent) {
  return std::make_unique<SpectrumCommand>(parent);
}

}  // namespace restitution::cli

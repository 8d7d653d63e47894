// `restitution soft`: a soft wall, exactly (soft_wall.hpp), beside the perturbation theory of
// paper Sec. V (perturbation.hpp).
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "chain_options.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "restitution/errors.hpp"
#include "restitution/perturbation.hpp"
#include "restitution/soft_wall.hpp"
#include "restitution/version.hpp"

namespace restitution::cli {
namespace {

struct Scan {
  double from = 0, to = 0;
  std::size_t count = 0;
};

Scan parse_scan(const std::string& text) {
  Scan s;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  long long count = 0;
  if (!(in >> s.from >> c1 >> s.to >> c2 >> count) || c1 != ':' || c2 != ':' || !in.eof() ||
      !(std::isfinite(s.from) && std::isfinite(s.to) && s.from > 0 && s.to >= s.from) ||
      count < 1 || count > 100000) {
    throw InputError("--zeta-scan",
                     "expected FROM:TO:COUNT with 0 < FROM <= TO and 1 <= COUNT <= 100000 "
                     "(log-spaced), got '" +
                         text + "'");
  }
  s.count = static_cast<std::size_t>(count);
  return s;
}

struct Row {  // everything one zeta gives
  double zeta = 0;
  SoftWallResult one_sided;
  WellResult well;
  double eq20 = 0, eq21 = NAN, omega1_first_order = 0;
};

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
    chain_.add_to(*app_);
    zeta_opt_ =
        app_->add_option("--zeta", zeta_, "Wall stiffness zeta, m/t0^2")->check(positive_finite());
    app_->add_option("--model", model_, "one-sided (default) or well")
        ->check(CLI::IsMember({"one-sided", "well"}))
        ->default_str("one-sided");
    app_->add_option("--velocity", velocity_, "Approach speed v_c, a/t0 (default 1)")
        ->check(positive_finite());
    app_->add_flag("--json", json_, "Print one JSON object on stdout instead of the summary");
    scan_opt_ =
        app_->add_option("--zeta-scan", scan_,
                         "FROM:TO:COUNT: eta(zeta) at COUNT log-spaced zeta, as CSV (both models, "
                         "Eq. 20, Eq. 21) on stdout or into --out/zeta_scan.csv");
    out_opt_ = app_->add_option("--out", out_, "Directory for zeta_scan.csv (with --zeta-scan)");
  }

  CLI::App* app() const override { return app_; }

  int run() override {
    const bool scanning = scan_opt_->count() > 0;
    if (scanning && zeta_opt_->count() > 0)
      throw InputError("--zeta", "conflicts with --zeta-scan");
    if (!scanning && zeta_opt_->count() == 0)
      throw InputError("--zeta", "is required (or --zeta-scan)");
    if (out_opt_->count() > 0 && !scanning) throw InputError("--out", "needs --zeta-scan");
    if (scanning && json_)
      throw InputError("--json", "conflicts with --zeta-scan (which writes CSV)");
    const Chain chain = chain_.chain();
    const Spectrum free = [&] {
      SpectrumProgressLine line;
      return spectrum(chain, chain_.spectrum_solver(), line.callback());
    }();
    return scanning ? run_scan(chain, free, parse_scan(scan_)) : run_one(chain, free);
  }

 private:
  CLI::App* app_ = nullptr;
  ChainOptions chain_;
  double zeta_ = 0, velocity_ = 1.0;
  std::string model_ = "one-sided", scan_, out_;
  bool json_ = false;
  CLI::Option *zeta_opt_ = nullptr, *scan_opt_ = nullptr, *out_opt_ = nullptr;

  Row solve(const Chain& chain, const Spectrum& free, double zeta, bool one_sided,
            bool well) const {
    Row row;
    row.zeta = zeta;
    if (one_sided) {
      SoftWallOptions o;
      o.zeta = zeta;
      o.velocity = velocity_;
      row.one_sided = run_soft_wall(chain, free, o);
    }
    if (well) row.well = run_harmonic_well(chain, free, zeta);
    row.eq20 = perturbative_inelasticity(chain, free, zeta);
    if (chain.homogeneous())
      row.eq21 = asymptotic_inelasticity(chain.size(), chain.springs[0] / chain.masses[0], zeta);
    row.omega1_first_order = first_order_frequencies(chain, free, zeta)[0];
    return row;
  }

  int run_one(const Chain& chain, const Spectrum& free) {
    const bool well = model_ == "well";
    const auto t0 = std::chrono::steady_clock::now();
    const Row row = solve(chain, free, zeta_, !well, true);  // the well gives omega'_1 for both
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double eta = well ? row.well.eta : row.one_sided.eta;
    const double inelasticity = well ? row.well.inelasticity : row.one_sided.inelasticity;
    const bool proved = well || row.one_sided.stop_reason == StopReason::receded;
    if (json_) {
      nlohmann::json doc = {
          {"n", chain.size()},
          {"model", model_},
          {"zeta", zeta_},
          {"eta", eta},
          {"inelasticity", inelasticity},
          {"eta_perturbative", 1.0 - row.eq20},
          {"inelasticity_perturbative", row.eq20},
          {"eta_asymptotic",
           std::isnan(row.eq21) ? nlohmann::json(nullptr) : nlohmann::json(1.0 - row.eq21)},
          {"inelasticity_asymptotic",
           std::isnan(row.eq21) ? nlohmann::json(nullptr) : nlohmann::json(row.eq21)},
          {"lowest_frequency", row.well.lowest_frequency},
          {"lowest_frequency_first_order", row.omega1_first_order},
          {"chain", chain.name},
          {"velocity", velocity_},
          {"spectrum_solver", free.solver},
          {"timing", {{"solve_s", seconds}}},
          {"peak_memory_mb", peak_memory_mb()},
          {"version", version},
          {"units", units_json()}};
      if (well) {
        doc["half_period"] = row.well.half_period;
        doc["velocity_ratio"] = row.well.velocity_ratio;
        doc["contacts"] = nullptr;
        doc["contact_time"] = row.well.half_period;
        doc["energy_error"] =
            0.0;  // one harmonic system: the solution conserves energy identically
        doc["stop_reason"] = "half_period";
      } else {
        const SoftWallResult& r = row.one_sided;
        doc["velocity_ratio"] = r.velocity_ratio;
        doc["contacts"] = r.contacts;
        doc["contact_time"] = r.contact_time;
        doc["energy_error"] = r.energy_error;
        doc["stop_reason"] = to_string(r.stop_reason);
        doc["passes"] = r.passes;
      }
      std::puts(doc.dump(2).c_str());
    } else {
      fmt::print("soft wall ({}, zeta = {}): {}\n", model_, zeta_, chain.name);
      fmt::print("  eta               {:.15f}   K_a/K_b (exact for this model)\n", eta);
      fmt::print("  inelasticity      {:.6e}   1 - eta\n", inelasticity);
      fmt::print("  Eq. 20            {:.6e}   1 - eta, perturbation theory\n", row.eq20);
      if (!std::isnan(row.eq21))
        fmt::print("  Eq. 21            {:.6e}   1 - eta, homogeneous asymptote as printed\n",
                   row.eq21);
      if (well) {
        fmt::print(
            "  half_period       {:.10g} t0   pi / omega'_1 (omega'_1 = {:.10g}, Eq. 17: "
            "{:.10g})\n",
            row.well.half_period, row.well.lowest_frequency, row.omega1_first_order);
      } else {
        fmt::print("  contacts          {}   separate contact phases\n", row.one_sided.contacts);
        fmt::print("  contact_time      {:.10g} t0\n", row.one_sided.contact_time);
        fmt::print("  energy_error      {:.2e}\n", row.one_sided.energy_error);
        fmt::print("  stop_reason       {}\n", to_string(row.one_sided.stop_reason));
      }
      fmt::print("  time              {:.3f} s\n", seconds);
    }
    if (!proved) {
      std::fprintf(stderr,
                   "warning: stopped before the end of contact was proved; eta is not final\n");
      return 3;
    }
    return 0;
  }

  int run_scan(const Chain& chain, const Spectrum& free, const Scan& scan) {
    std::ofstream file;
    if (out_opt_->count() > 0) {
      const std::filesystem::path path = record_directory(out_) / "zeta_scan.csv";
      file.open(path);
      if (!file) throw InputError("--out", "cannot write " + path.string());
    }
    std::ostream& out = file.is_open() ? static_cast<std::ostream&>(file) : std::cout;
    out << "zeta[m/t0^2],eta_one_sided,inelasticity_one_sided,contacts,contact_time[t0],eta_well,"
           "inelasticity_well,inelasticity_eq20,inelasticity_eq21\n";
    out.precision(17);
    bool all_proved = true;
    for (std::size_t i = 0; i < scan.count; ++i) {
      const double zeta =
          scan.count == 1
              ? scan.from
              : scan.from * std::pow(scan.to / scan.from,
                                     static_cast<double>(i) / static_cast<double>(scan.count - 1));
      const Row row = solve(chain, free, zeta, true, true);
      all_proved = all_proved && row.one_sided.stop_reason == StopReason::receded;
      out << zeta << ',' << row.one_sided.eta << ',' << row.one_sided.inelasticity << ','
          << row.one_sided.contacts << ',' << row.one_sided.contact_time << ',' << row.well.eta
          << ',' << row.well.inelasticity << ',' << row.eq20 << ',';
      if (std::isnan(row.eq21)) {
        out << "nan";
      } else {
        out << row.eq21;
      }
      out << '\n';
      out.flush();  // a killed scan keeps every finished row
      if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\rzeta %zu of %zu   ", i + 1, scan.count);
    }
    if (isatty(STDERR_FILENO)) std::fputs("\n", stderr);
    if (!all_proved) {
      std::fprintf(stderr, "warning: some one-sided runs stopped before the end was proved\n");
      return 3;
    }
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> make_soft_command(CLI::App& parent) {
  return std::make_unique<SoftCommand>(parent);
}

}  // namespace restitution::cli

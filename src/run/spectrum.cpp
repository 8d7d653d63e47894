// The `spectrum` solver's point: the normal modes the solvers use (spectrum.hpp), free or with
// particle 1 on a wall spring (the harmonic well's K'), as a CSV file and a JSON document.
#include "restitution/spectrum.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <limits>
#include <ostream>

#include "chain_fields.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "run_support.hpp"
#include "solvers.hpp"

namespace restitution::run {
namespace {

std::vector<PointField> spectrum_fields() {
  std::vector<PointField> f = chain_fields();
  PointField zeta;
  zeta.name = "zeta";
  zeta.fallback = 0.0;  // (not given: the free chain's modes)
  zeta.lo = 0;
  zeta.lo_closed = false;
  zeta.help = "Wall spring on particle 1, m/t0^2 (the modes of K')";
  f.push_back(zeta);
  f.push_back(run_field("out", FieldType::text, nullptr));
  describe(f, "out", "Write the modes to this CSV file: j, omega_j[1/t0], g_j");
  f.push_back(run_field("force", FieldType::flag, false));
  describe(f, "force", "Replace the --out file if it exists");
  return f;
}

void check_spectrum(const PointOptions& p) {
  if (p.given("zeta") && p.text("solver") == "closed-form")
    throw InputError("solver", "the wall spectrum has no closed form; use general or lapack");
  check_chain(p);
}

RunOutcome run_spectrum(const PointOptions& p, const RunContext& ctx) {
  check_spectrum(p);
  const Chain chain = build_chain(p);
  if (spectrum_solver_of(p) == SpectrumSolver::closed_form && !chain.homogeneous())
    throw InputError("solver", "closed-form needs a homogeneous chain (equal masses and springs)");
  const files::OutputRule rule{"out", "spectrum CSV", p.flag("force"), nullptr};
  const std::string& out = p.text("out");
  if (p.given("out")) {  // refused before the work, not after it
    const std::filesystem::path parent = std::filesystem::path(out).parent_path();
    if (!parent.empty()) record_directory(parent.string(), true);  // a file's folder
    files::check_output(out, rule);
  }
  const Stopwatch clock;
  const SpectrumProgress progress =
      ctx.spectrum_progress ? ctx.spectrum_progress() : SpectrumProgress{};
  const Spectrum s = p.given("zeta")
                         ? wall_spectrum(chain, p.number("zeta"), spectrum_solver_of(p), progress)
                         : spectrum(chain, spectrum_solver_of(p), progress);
  const double seconds = clock.seconds();
  if (p.given("out")) {
    files::AtomicFile file(out, rule);
    std::ostream& csv = file.out();
    csv.precision(17);
    csv << "j,omega_j[1/t0],g_j\n";
    for (std::size_t j = 0; j < s.size(); ++j)
      csv << j + 1 << ',' << s.omega[j] << ',' << s.g[j] << '\n';
    file.commit();
  }
  RunOutcome outcome;
  nlohmann::json doc = metadata(p, chain, 1.0);
  doc.erase("velocity");  // (the modes do not depend on it)
  doc["n"] = chain.size();
  doc["solver"] = s.solver;
  doc["wall_zeta"] = p.given("zeta") ? nlohmann::json(p.number("zeta")) : nlohmann::json();
  doc["completeness_error"] = s.completeness_error;
  doc["long_double_weights"] = s.long_double_weights;
  doc["twisted_weights"] = s.twisted_weights;
  doc["omega"] = s.omega;
  doc["g"] = s.g;
  doc["timing"] = {{"spectrum_s", seconds}};
  outcome.doc = std::move(doc);
  outcome.summary = fmt::format("spectrum: {} modes ({}) in {:.3f} s{}\n", s.size(), s.solver,
                                seconds, p.given("out") ? " -> " + out : std::string());
  return outcome;
}

}  // namespace

Solver spectrum_solver() {
  Solver s;
  s.name = "spectrum";
  s.summary = "the normal modes of a chain (omega_j, g_j), free or on a wall spring";
  s.docs = OptionGroup::spectrum;
  s.sweeps = false;  // (a result of arrays: a sweep's rows hold scalars)
  s.fields = spectrum_fields();
  s.check = check_spectrum;
  s.run = run_spectrum;
  s.output_required = true;
  s.description =
      "The normal modes of a chain: frequencies omega_j (ascending; omega_1 = 0 is the c.m.\n"
      "mode) and the first components g_j of the normalised mass-weighted eigenvectors, the\n"
      "two things the hard-wall mapping needs. With --zeta, the modes with particle 1 on a wall\n"
      "spring zeta (the harmonic well of paper Sec. V).";
  s.footer =
      "Examples:\n"
      "  restitution spectrum --n 2000 --solver general --out modes.csv\n"
      "  restitution spectrum --preset cushioned --n 33 --json\n"
      "Units: omega in 1/t0; g dimensionless.";
  return s;
}

}  // namespace restitution::run

// The hard wall (hard_wall.hpp) with its records (recorders.hpp).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>

#include "bind.hpp"
#include "restitution/errors.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/recorders.hpp"

namespace restitution::python {
namespace {

// A hard-wall run with the records it was asked for.
struct HardWallRun {
  HardWallResult result;
  std::vector<std::size_t> modes;  // 1-based
  std::vector<std::vector<double>> mode_energies;
  std::vector<double> final_energies, omega;
  Trajectory trajectory;
};

bool wants(const std::vector<std::string>& record, const char* name) {
  return std::find(record.begin(), record.end(), name) != record.end();
}

// modes=None: all for n <= 64, else 1..10 (as the CLI); "all"; or 1-based mode numbers.
std::vector<std::size_t> chosen_modes(const py::object& modes, std::size_t n) {
  std::vector<std::size_t> chosen;
  if (modes.is_none()) {
    chosen.resize(n > 64 ? 10 : n);
    std::iota(chosen.begin(), chosen.end(), std::size_t{1});
  } else if (py::isinstance<py::str>(modes)) {
    if (modes.cast<std::string>() != "all") throw InputError("modes", "a list of modes or 'all'");
    chosen.resize(n);
    std::iota(chosen.begin(), chosen.end(), std::size_t{1});
  } else {
    chosen = modes.cast<std::vector<std::size_t>>();
  }
  for (std::size_t j : chosen) {
    if (j < 1 || j > n)
      throw InputError("modes", "mode " + std::to_string(j) + " is not in 1.." + std::to_string(n));
  }
  return chosen;
}

HardWallRun run(const Chain& chain, double velocity, const std::vector<std::string>& record,
                const py::object& modes, std::optional<double> record_dt,
                const std::string& precision, bool reference, const std::string& engine,
                const std::string& solver, std::size_t max_impacts, int threads) {
  validate(chain);
  const ThreadScope scope(threads);
  for (const std::string& r : record) {
    if (r != "impacts" && r != "modes" && r != "trajectory")
      throw InputError("record", "must name impacts, modes or trajectory, not '" + r + "'");
  }
  HardWallOptions options;
  options.velocity = velocity;
  options.precision = parse<Precision>(precision, "precision");
  options.reference = reference;
  options.engine = parse<HardWallEngine>(engine, "engine");
  options.max_impacts = max_impacts;
  const SpectrumSolver spectrum_solver = parse<SpectrumSolver>(solver, "solver");
  const bool want_modes = wants(record, "modes"), want_traj = wants(record, "trajectory");
  if (!modes.is_none() && !want_modes) throw InputError("modes", "needs record=['modes']");
  if (record_dt && !want_traj) throw InputError("record_dt", "needs record=['trajectory']");
  if (options.precision == Precision::extended && (want_modes || want_traj))
    throw InputError("precision", "records need double precision");
  if (want_traj && chain.size() > max_normal_modes_size)
    throw InputError("record", "trajectory needs n <= " + std::to_string(max_normal_modes_size));

  HardWallRun out;
  std::optional<ModeEnergyRecorder> energies;
  std::optional<FinalModeRecorder> final_modes;
  std::optional<TrajectoryRecorder> trajectory;
  if (want_modes) {
    out.modes = chosen_modes(modes, chain.size());
    std::vector<std::size_t> zero_based;
    for (std::size_t j : out.modes) zero_based.push_back(j - 1);
    energies.emplace(zero_based);
    final_modes.emplace();
  }
  PythonInterrupt interrupt;
  {
    py::gil_scoped_release release;
    const Spectrum s = interruptible_spectrum(chain, spectrum_solver, interrupt);
    if (want_traj) {
      trajectory.emplace(chain,
                         record_dt ? *record_dt : 2.0 * std::numbers::pi / s.omega.back() / 20.0);
    }
    ObserverList observers{&interrupt, energies ? &*energies : nullptr,
                           final_modes ? &*final_modes : nullptr,
                           trajectory ? &*trajectory : nullptr};
    out.result = hard_wall(chain, s, options, &observers);
  }
  interrupt.raise_if_interrupted();
  warn_if_not_final(out.result.stop_reason, "hard_wall");
  if (energies) out.mode_energies = energies->energies();
  if (final_modes) {
    out.final_energies = final_modes->energies();
    out.omega = final_modes->omega();
  }
  if (trajectory) out.trajectory = trajectory->trajectory();
  return out;
}

}  // namespace

void bind_hard_wall(py::module_& m) {
  py::class_<HardWallRun> cls(m, "HardWallResult",
                              R"(The outcome of a hard-wall collision (field names as in C++).

>>> r = restitution.hard_wall(restitution.homogeneous(2))
>>> r.collisions, round(r.eta, 12), r.stop_reason
(2, 1.0, 'receded')
)");
  bind_fields<HardWallResult>(
      cls, [](const HardWallRun& r) -> const HardWallResult& { return r.result; });
  cls.def_property_readonly(
         "lambda_", [](const HardWallRun& r) { return r.result.lambda; },
         "lambda (`lambda` is a Python keyword: getattr(r, 'lambda') works too)")
      .def_readonly("modes", &HardWallRun::modes, "the recorded modes, 1-based")
      .def_property_readonly(
          "mode_energies",
          [](const HardWallRun& r) { return matrix(r.mode_energies, r.modes.size()); },
          "E_j^(p): rows p = 0..f (0: before the first impact), one column per recorded mode "
          "(m a^2/t0^2)")
      .def_property_readonly(
          "final_energies", [](const HardWallRun& r) { return array(r.final_energies); },
          "E_j^(f) for every mode j = 1..n (record=['modes']) (m a^2/t0^2)")
      .def_property_readonly(
          "omega", [](const HardWallRun& r) { return array(r.omega); },
          "omega_j beside final_energies (1/t0)")
      .def_property_readonly(
          "trajectory_times", [](const HardWallRun& r) { return array(r.trajectory.times); },
          "the trajectory's times (t0)")
      .def_property_readonly(
          "trajectory",
          [](const HardWallRun& r) {
            return matrix(r.trajectory.positions,
                          r.trajectory.positions.empty() ? 0 : r.trajectory.positions[0].size());
          },
          "x_i(t): one row per time in trajectory_times, one column per particle (a)")
      .def("__repr__", [](const HardWallRun& r) {
        return "<HardWallResult n=" + std::to_string(r.result.n) +
               " eta=" + py::repr(py::float_(r.result.eta)).cast<std::string>() + ">";
      });
  m.def("hard_wall", &run, py::arg("chain"), py::arg("velocity") = 1.0,
        py::arg("record") = std::vector<std::string>{}, py::arg("modes") = py::none(),
        py::arg("record_dt") = py::none(), py::arg("precision") = "double",
        py::arg("reference") = false, py::arg("engine") = "auto", py::arg("solver") = "auto",
        py::arg("max_impacts") = 0, py::arg("threads") = 0,
        docstring("The chain hits a hard wall; exact normal-mode dynamics (paper Eqs. 8-13).",
                  OptionGroup::hard,
                  {"velocity", "record", "modes", "record-dt", "precision", "reference", "engine",
                   "max-impacts", "threads"},
                  R"(>>> chain = restitution.homogeneous(9, k=8.0)
>>> r = restitution.hard_wall(chain, record=["modes"], modes=[1, 2])
>>> r.mode_energies.shape, int(r.mode_energies[:, 1].argmax())
((9, 2), 4)
)")
            .c_str());
}

}  // namespace restitution::python

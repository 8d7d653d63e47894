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
#include "run/hard_records.hpp"

namespace restitution::python {
namespace {

// A hard-wall run with the records it was asked for, each kept in one block so that Python
// sees it as a view: mode_energies (f + 1) x modes and trajectory_positions times x n, by rows.
struct HardWallRun {
  HardWallResult result;
  std::vector<std::size_t> modes;  // 1-based
  std::vector<double> mode_energies;
  std::vector<double> final_energies, omega;
  std::vector<double> trajectory_times, trajectory_positions;
  std::size_t particles = 0;  // columns of trajectory_positions

  bool operator==(const HardWallRun& o) const {
    return same_result(result, o.result) && modes == o.modes &&
           same(mode_energies, o.mode_energies) && same(final_energies, o.final_energies) &&
           same(omega, o.omega) && same(trajectory_times, o.trajectory_times) &&
           same(trajectory_positions, o.trajectory_positions) && particles == o.particles;
  }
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
    try {
      chosen = modes.cast<std::vector<std::size_t>>();
    } catch (const py::cast_error&) {
      throw py::type_error("modes: a list of 1-based mode numbers or 'all', not " +
                           py::str(modes.get_type().attr("__name__")).cast<std::string>());
    }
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
                const std::string& solver, std::size_t max_impacts, int threads,
                const py::object& given_spectrum, const py::object& progress) {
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
  run::check_hard_wall_records(chain, options, want_modes, want_traj);
  HardWallRun out;
  std::vector<std::size_t> followed;  // (0-based; empty: the default)
  if (want_modes && !modes.is_none()) {
    if (chosen_engine(chain, options) == HardWallEngine::convolution)
      throw InputError("modes", "per-impact mode energies need engine=\"modes\"");
    for (std::size_t j : chosen_modes(modes, chain.size())) followed.push_back(j - 1);
  }
  PythonInterrupt interrupt(progress);
  const Spectrum s = chosen_spectrum(chain, given_spectrum, spectrum_solver, interrupt);
  interrupt.raise_if_interrupted();
  run::HardWallRecords records = [&] {
    try {
      return run::hard_wall_records(chain, s, options, want_modes, want_traj, followed,
                                    record_dt ? *record_dt : 0.0);
    } catch (const InputError& e) {  // (Python's keyword)
      if (e.field() != "record-dt") throw;
      throw InputError("record_dt", e.message());
    }
  }();
  if (records.mode_energies)
    for (std::size_t j : records.mode_energies->modes()) out.modes.push_back(j + 1);
  {
    py::gil_scoped_release release;
    ObserverList observers = records.observers(&interrupt);
    out.result = hard_wall(chain, s, options, &observers);
  }
  interrupt.raise_if_interrupted();
  interrupt.finish(out.result.contact_time);
  interrupt.raise_if_interrupted();
  warn_if_not_final(out.result.stop_reason, "hard_wall");
  if (records.mode_energies) out.mode_energies = flatten(records.mode_energies->energies());
  if (records.final_modes) {
    out.final_energies = records.final_modes->energies();
    out.omega = records.final_modes->omega();
  }
  if (records.trajectory) {
    const Trajectory& t = records.trajectory->trajectory();
    out.trajectory_times = t.times;
    out.particles = t.positions.empty() ? 0 : t.positions.front().size();
    out.trajectory_positions = flatten(t.positions);
  }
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
  cls.attr("__hash__") = py::none();  // compared by content (__eq__ below)
  cls.def_property_readonly(
         "lambda_", [](const HardWallRun& r) { return r.result.lambda; },
         "float: lambda (`lambda` is a Python keyword: getattr(r, 'lambda') works too)")
      .def_readonly("modes", &HardWallRun::modes, "List[int]: the recorded modes, 1-based")
      .def_property_readonly(
          "mode_energies",
          [](py::object self) {
            const auto& r = self.cast<const HardWallRun&>();
            const auto columns = static_cast<py::ssize_t>(r.modes.size());
            const auto rows =
                columns ? static_cast<py::ssize_t>(r.mode_energies.size()) / columns : 0;
            return view(r.mode_energies.data(), {rows, columns}, self);
          },
          "numpy.ndarray: E_j^(p), rows p = 0..f (0: before the first impact), one column per "
          "recorded mode "
          "(m a^2/t0^2)")
      .def_property_readonly(
          "final_energies",
          [](py::object self) {
            return view(self.cast<const HardWallRun&>().final_energies, self);
          },
          "numpy.ndarray: E_j^(f) for every mode j = 1..n (record=['modes']) (m a^2/t0^2)")
      .def_property_readonly(
          "omega",
          [](py::object self) { return view(self.cast<const HardWallRun&>().omega, self); },
          "numpy.ndarray: omega_j beside final_energies (1/t0)")
      .def_property_readonly(
          "trajectory_times",
          [](py::object self) {
            return view(self.cast<const HardWallRun&>().trajectory_times, self);
          },
          "numpy.ndarray: the trajectory's times (t0)")
      .def_property_readonly(
          "trajectory",
          [](py::object self) {
            const auto& r = self.cast<const HardWallRun&>();
            return view(r.trajectory_positions.data(),
                        {static_cast<py::ssize_t>(r.trajectory_times.size()),
                         static_cast<py::ssize_t>(r.particles)},
                        self);
          },
          "numpy.ndarray: x_i(t), one row per time in trajectory_times, one column per particle "
          "(a)")
      .def(
          "__eq__",
          [](const HardWallRun& a, const py::object& b) {
            return py::isinstance<HardWallRun>(b) && a == b.cast<const HardWallRun&>();
          },
          py::is_operator())
      .def(py::pickle(
          [](const HardWallRun& r) {
            py::dict d = result_state(r.result);
            d["_modes"] = r.modes;
            d["_mode_energies"] = r.mode_energies;
            d["_final_energies"] = r.final_energies;
            d["_omega"] = r.omega;
            d["_trajectory_times"] = r.trajectory_times;
            d["_trajectory_positions"] = r.trajectory_positions;
            d["_particles"] = r.particles;
            return d;
          },
          [](const py::dict& d) {
            HardWallRun r;
            r.result = result_from_state<HardWallResult>(d);
            r.modes = d["_modes"].cast<std::vector<std::size_t>>();
            r.mode_energies = d["_mode_energies"].cast<std::vector<double>>();
            r.final_energies = d["_final_energies"].cast<std::vector<double>>();
            r.omega = d["_omega"].cast<std::vector<double>>();
            r.trajectory_times = d["_trajectory_times"].cast<std::vector<double>>();
            r.trajectory_positions = d["_trajectory_positions"].cast<std::vector<double>>();
            r.particles = d["_particles"].cast<std::size_t>();
            return r;
          }))
      .def("__repr__", [](const HardWallRun& r) {
        return "<HardWallResult n=" + std::to_string(r.result.n) +
               " eta=" + py::repr(py::float_(r.result.eta)).cast<std::string>() + ">";
      });
  m.def("hard_wall", &run, py::arg("chain"), py::arg("velocity") = 1.0,
        py::arg("record") = std::vector<std::string>{}, py::arg("modes") = py::none(),
        py::arg("record_dt") = py::none(), py::arg("precision") = "double",
        py::arg("reference") = false, py::arg("engine") = "auto", py::arg("solver") = "auto",
        py::arg("max_impacts") = 0, py::arg("threads") = 0, py::arg("spectrum") = py::none(),
        py::arg("progress") = py::none(),
        docstring("The chain hits a hard wall; exact normal-mode dynamics (paper Eqs. 8-13).\n\n"
                  "spectrum: a Spectrum of this chain to reuse (restitution.spectrum(chain));\n"
                  "  None computes it. progress: None, or progress(impacts, time) called every\n"
                  "  0.1 s and at the end (e.g. tqdm: lambda p, t: bar.update(p - bar.n)).",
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

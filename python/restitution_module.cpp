// The Python module `restitution`: the library's chains, spectra, hard and soft walls, MD and
// perturbation theory for notebooks. Results are small read-only objects whose field names are
// the C++ names (hard_wall.hpp, soft_wall.hpp, md.hpp); records come back as numpy arrays.
// Mode indices are 1-based here, as on the CLI and in the paper (1 = c.m. mode).
// Bad input raises ValueError with the field's name, as the CLI's one-line errors do.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/errors.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/io.hpp"
#include "restitution/md.hpp"
#include "restitution/observers.hpp"
#include "restitution/perturbation.hpp"
#include "restitution/soft_wall.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/version.hpp"

namespace py = pybind11;
using namespace restitution;

namespace {

py::array_t<double> array(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::array_t<double> matrix(const std::vector<std::vector<double>>& rows, std::size_t columns) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(columns)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < columns; ++j)
      m(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = rows[i][j];
  return a;
}

// A hard-wall run with the records it was asked for.
struct HardWallRun : HardWallResult {
  std::vector<std::size_t> modes;  // 1-based
  std::vector<std::vector<double>> mode_energies;
  std::vector<double> final_energies, omega;
  Trajectory trajectory;
};

SpectrumSolver solver_from(const std::string& s) {
  if (s == "auto") return SpectrumSolver::automatic;
  if (s == "closed-form") return SpectrumSolver::closed_form;
  if (s == "general") return SpectrumSolver::general;
  if (s == "lapack") return SpectrumSolver::lapack;
  throw InputError("solver", "must be auto, closed-form, general or lapack, not '" + s + "'");
}

HardWallRun hard_wall(const Chain& chain, double velocity, py::object modes, bool final_modes,
                      std::optional<double> trajectory_dt, bool fast_path,
                      const std::string& precision, const std::string& solver) {
  validate(chain);
  HardWallOptions options;
  options.velocity = velocity;
  options.fast_path = fast_path;
  RecorderSet rec;
  std::vector<std::size_t> chosen;
  if (!modes.is_none()) {
    if (py::isinstance<py::str>(modes)) {
      if (modes.cast<std::string>() != "all") throw InputError("modes", "a list of modes or 'all'");
      chosen.resize(chain.size());
      std::iota(chosen.begin(), chosen.end(), std::size_t{1});
    } else {
      chosen = modes.cast<std::vector<std::size_t>>();
    }
    std::vector<std::size_t> zero_based;
    for (std::size_t j : chosen) {
      if (j < 1 || j > chain.size())
        throw InputError("modes", "mode " + std::to_string(j) + " is not in 1.." +
                                      std::to_string(chain.size()));
      zero_based.push_back(j - 1);
    }
    rec.mode_energies.emplace(zero_based);
  }
  if (final_modes) rec.final_modes.emplace();
  if (trajectory_dt) rec.trajectory.emplace(chain, *trajectory_dt);
  if (precision != "double" && precision != "extended")
    throw InputError("precision", "must be double or extended");
  if (precision == "extended" && (rec.mode_energies || rec.final_modes || rec.trajectory))
    throw InputError("precision", "records need double precision");
  HardWallRun run;
  {
    py::gil_scoped_release release;
    const Spectrum s = spectrum(chain, solver_from(solver));
    static_cast<HardWallResult&>(run) =
        precision == "extended" ? run_hard_wall<long double>(chain, s, options)
                                : run_hard_wall<double>(chain, s, options, rec);
  }
  run.modes = chosen;
  if (rec.mode_energies) run.mode_energies = rec.mode_energies->energies();
  if (rec.final_modes) {
    run.final_energies = rec.final_modes->energies();
    run.omega = rec.final_modes->omega();
  }
  if (rec.trajectory) run.trajectory = rec.trajectory->trajectory();
  return run;
}

MdOptions md_options(const std::string& integrator, double dt, const std::string& wall,
                     double zeta, double velocity, const std::string& impact, double duration) {
  MdOptions o;
  if (integrator == "euler-cromer") {
    o.integrator = Integrator::euler_cromer;
  } else if (integrator == "velocity-verlet") {
    o.integrator = Integrator::velocity_verlet;
  } else {
    throw InputError("integrator", "must be euler-cromer or velocity-verlet");
  }
  if (wall == "hard") {
    o.wall = WallKind::hard;
  } else if (wall == "soft") {
    o.wall = WallKind::soft;
  } else if (wall == "well") {
    o.wall = WallKind::well;
  } else {
    throw InputError("wall", "must be hard, soft or well");
  }
  if (impact == "auto") {
    o.impact = ImpactRule::automatic;
  } else if (impact == "located") {
    o.impact = ImpactRule::located;
  } else if (impact == "step-end") {
    o.impact = ImpactRule::step_end;
  } else {
    throw InputError("impact", "must be auto, located or step-end");
  }
  o.dt = dt;
  o.zeta = zeta;
  o.velocity = velocity;
  o.duration = duration;
  return o;
}

template <class T>
std::string repr(const char* kind, const T& r) {
  return std::string("<") + kind + " n=" + std::to_string(r.n) + " eta=" + py::repr(py::float_(r.eta)).cast<std::string>() + ">";
}

}  // namespace

PYBIND11_MODULE(restitution, m) {
  m.doc() = R"(Coefficient of restitution of one-dimensional harmonic chains, computed exactly.

A chain of point masses and springs moves at -v_c towards a wall at x = 0; eta = K_a / K_b is the
ratio of translational kinetic energy after and before (units m = a = v_c = 1 by default).

>>> import restitution as rs
>>> r = rs.hard_wall(rs.homogeneous(9, k=8.0))
>>> r.collisions, round(r.eta, 6)
(8, 0.908764)
)";
  m.attr("__version__") = version;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  // ---- chains ----
  py::class_<Chain>(m, "Chain", R"(A harmonic chain: masses m_i (wall side first), springs k_i.

>>> c = restitution.Chain(springs=[1.0, 2.0], masses=[1.0, 1.0, 2.0])
>>> c.size(), c.total_mass()
(3, 4.0)
)")
      .def(py::init([](std::vector<double> springs, std::optional<std::vector<double>> masses,
                       double spacing) {
             Chain c;
             c.springs = std::move(springs);
             c.masses = masses ? std::move(*masses) : std::vector<double>(c.springs.size() + 1, 1.0);
             c.spacing = spacing;
             c.name = "custom(n=" + std::to_string(c.masses.size()) + ")";
             validate(c);
             return c;
           }),
           py::arg("springs"), py::arg("masses") = py::none(), py::arg("spacing") = 1.0)
      .def_property_readonly("masses", [](const Chain& c) { return array(c.masses); })
      .def_property_readonly("springs", [](const Chain& c) { return array(c.springs); })
      .def_readonly("spacing", &Chain::spacing)
      .def_readonly("name", &Chain::name)
      .def("size", &Chain::size, "Number of particles n.")
      .def("total_mass", &Chain::total_mass, "M = sum m_i.")
      .def("homogeneous", &Chain::homogeneous, "Equal masses and springs (closed-form spectrum).")
      .def("__len__", &Chain::size)
      .def("__repr__", [](const Chain& c) { return "<Chain " + c.name + ">"; });
  m.def("homogeneous", &homogeneous, py::arg("n"), py::arg("k") = 1.0,
        R"(The homogeneous chain: n unit masses, springs k.

>>> restitution.homogeneous(9, k=8.0).springs[0]
8.0
)");
  m.def("cushioned", &cushioned, py::arg("n"), py::arg("ratio"),
        R"(The cushioned chain (paper Sec. IV): front floor((n-1)/2) springs k_w, the rest k_s,
ratio = k_w / k_s, series stiffness 1.

>>> c = restitution.cushioned(33, 0.2)
>>> round(c.springs[0], 6), round(c.springs[-1], 6)
(19.2, 96.0)
)");
  m.def("random_chain", &random_chain, py::arg("n"), py::arg("seed"), py::arg("spread") = 0.5,
        py::arg("mass_spread") = 0.0,
        R"(Springs k_i = 1 + spread (2u - 1), masses likewise with mass_spread; a seed gives the
same chain on every platform.

>>> len(restitution.random_chain(10, seed=1))
10
)");
  m.def("chain_from_json", [](const std::string& text) { return chain_from_json(text, "json"); },
        py::arg("text"), R"(A chain from the CLI's chain-file JSON.

>>> restitution.chain_from_json('{"springs": [1, 1]}').size()
3
)");

  // ---- spectra ----
  py::class_<Spectrum>(m, "Spectrum", R"(Normal modes: omega (ascending, omega[0] = 0) and g.

>>> s = restitution.spectrum(restitution.homogeneous(9))
>>> s.size(), s.omega[0], round(float((s.g ** 2).sum()), 12)
(9, 0.0, 1.0)
)")
      .def_property_readonly("omega", [](const Spectrum& s) { return array(s.omega); })
      .def_property_readonly("g", [](const Spectrum& s) { return array(s.g); })
      .def_readonly("solver", &Spectrum::solver)
      .def_readonly("completeness_error", &Spectrum::completeness_error)
      .def_readonly("long_double_weights", &Spectrum::long_double_weights)
      .def_readonly("twisted_weights", &Spectrum::twisted_weights)
      .def("size", &Spectrum::size);
  m.def(
      "spectrum",
      [](const Chain& c, const std::string& solver) {
        py::gil_scoped_release release;
        return spectrum(c, solver_from(solver));
      },
      py::arg("chain"), py::arg("solver") = "auto",
      R"(Frequencies omega_j and first components g_j of the mass-weighted eigenvectors.
solver: "auto" (closed form for homogeneous chains), "closed-form", "general" or "lapack"
(LAPACK's dqds and dlar1v: slower, an independent cross-check of "general").

>>> s = restitution.spectrum(restitution.homogeneous(4), solver="general")
>>> round(s.omega[1], 12) == round(2 * __import__("math").sin(__import__("math").pi / 8), 12)
True
)");
  m.def(
      "wall_spectrum",
      [](const Chain& c, double zeta, const std::string& solver) {
        py::gil_scoped_release release;
        return wall_spectrum(c, zeta, solver_from(solver));
      },
      py::arg("chain"), py::arg("zeta"), py::arg("solver") = "general",
      R"(The modes with particle 1 in a harmonic well zeta (K' of paper Sec. V); no zero mode.
solver: "general" (the default) or "lapack".

>>> restitution.wall_spectrum(restitution.homogeneous(3), 1.0).omega[0] > 0
True
)");

  // ---- hard wall ----
  py::class_<HardWallRun>(m, "HardWallResult", R"(The outcome of a hard-wall collision (field names as in C++).

>>> r = restitution.hard_wall(restitution.homogeneous(2))
>>> r.collisions, round(r.eta, 12), r.stop_reason
(2, 1.0, 'receded')
)")
      .def_readonly("n", &HardWallResult::n)
      .def_readonly("eta", &HardWallResult::eta, "K_a / K_b")
      .def_readonly("velocity_ratio", &HardWallResult::velocity_ratio, "V_after / v_c")
      .def_readonly("inelasticity", &HardWallResult::inelasticity, "1 - eta, full precision")
      .def_readonly("collisions", &HardWallResult::collisions, "f, impacts of particle 1")
      .def_readonly("contact_time", &HardWallResult::contact_time, "T = t_f - t_1")
      .def_readonly("energy_error", &HardWallResult::energy_error)
      .def_readonly("cm_velocity", &HardWallResult::cm_velocity)
      .def_readonly("impulse", &HardWallResult::impulse)
      .def_readonly("plateau_interval", &HardWallResult::plateau_interval)
      .def_readonly("plateau_speed", &HardWallResult::plateau_speed)
      .def_readonly("lambda_", &HardWallResult::lambda,
                    "lambda (C++ name; `lambda` is a Python keyword: getattr(r, 'lambda') works)")
      .def_readonly("lambda", &HardWallResult::lambda)
      .def_readonly("kappa", &HardWallResult::kappa)
      .def_readonly("grazes", &HardWallResult::grazes)
      .def_readonly("passes", &HardWallResult::passes)
      .def_readonly("evaluations", &HardWallResult::evaluations)
      .def_property_readonly("stop_reason",
                             [](const HardWallRun& r) { return std::string(to_string(r.stop_reason)); })
      .def_property_readonly("impact_times", [](const HardWallRun& r) { return array(r.impact_times); })
      .def_property_readonly("impact_speeds",
                             [](const HardWallRun& r) { return array(r.impact_speeds); })
      .def_readonly("modes", &HardWallRun::modes, "the recorded modes, 1-based")
      .def_property_readonly(
          "mode_energies",
          [](const HardWallRun& r) { return matrix(r.mode_energies, r.modes.size()); },
          "E_j^(p): rows p = 0..f (0: before the first impact), one column per recorded mode")
      .def_property_readonly("final_energies",
                             [](const HardWallRun& r) { return array(r.final_energies); },
                             "E_j^(f) for every mode j = 1..n (final_modes=True)")
      .def_property_readonly("omega", [](const HardWallRun& r) { return array(r.omega); },
                             "omega_j beside final_energies")
      .def_property_readonly("trajectory_times",
                             [](const HardWallRun& r) { return array(r.trajectory.times); })
      .def_property_readonly(
          "trajectory",
          [](const HardWallRun& r) {
            return matrix(r.trajectory.positions,
                          r.trajectory.positions.empty() ? 0 : r.trajectory.positions[0].size());
          },
          "x_i(t): one row per time in trajectory_times, one column per particle")
      .def("to_dict", [](const HardWallRun& r) {
        return py::module_::import("json").attr("loads")(to_json(r).dump());
      }, "The scalars, with the keys of `restitution hard --json`.")
      .def("__repr__", [](const HardWallRun& r) { return repr("HardWallResult", r); });
  m.def("hard_wall", &hard_wall, py::arg("chain"), py::arg("velocity") = 1.0,
        py::arg("modes") = py::none(), py::arg("final_modes") = false,
        py::arg("trajectory_dt") = py::none(), py::arg("fast_path") = true,
        py::arg("precision") = "double", py::arg("solver") = "auto",
        R"(The chain hits a hard wall; exact normal-mode dynamics (paper Eqs. 8-13).

modes: 1-based modes whose energies E_j^(p) to record after every impact, or "all";
final_modes: record E_j^(f) for all j; trajectory_dt: sample x_i(t) (n <= 4000);
precision: "double" or "extended" (long double, a check of the digits).

>>> r = restitution.hard_wall(restitution.homogeneous(9, k=8.0), modes=[1, 2])
>>> r.mode_energies.shape, int(r.mode_energies[:, 1].argmax())
((9, 2), 4)
)");

  // ---- soft walls ----
  py::class_<SoftWallResult>(m, "SoftWallResult", R"(The exact one-sided soft wall's outcome.

>>> r = restitution.soft_wall(restitution.homogeneous(5), zeta=1.0)
>>> r.contacts >= 1 and r.energy_error < 1e-12
True
)")
      .def_readonly("n", &SoftWallResult::n)
      .def_readonly("eta", &SoftWallResult::eta)
      .def_readonly("velocity_ratio", &SoftWallResult::velocity_ratio)
      .def_readonly("inelasticity", &SoftWallResult::inelasticity)
      .def_readonly("contacts", &SoftWallResult::contacts)
      .def_readonly("contact_time", &SoftWallResult::contact_time)
      .def_readonly("energy_error", &SoftWallResult::energy_error)
      .def_readonly("cm_velocity", &SoftWallResult::cm_velocity)
      .def_readonly("passes", &SoftWallResult::passes)
      .def_readonly("grazes", &SoftWallResult::grazes)
      .def_property_readonly("stop_reason",
                             [](const SoftWallResult& r) { return std::string(to_string(r.stop_reason)); })
      .def_property_readonly("contact_starts", [](const SoftWallResult& r) { return array(r.contact_starts); })
      .def_property_readonly("contact_ends", [](const SoftWallResult& r) { return array(r.contact_ends); })
      .def_property_readonly("entry_speeds", [](const SoftWallResult& r) { return array(r.entry_speeds); })
      .def("__repr__", [](const SoftWallResult& r) { return repr("SoftWallResult", r); });
  py::class_<WellResult>(m, "WellResult", R"(The harmonic well after half a period of its lowest mode.

>>> w = restitution.harmonic_well(restitution.homogeneous(4), 1e-3)
>>> round(w.half_period * w.lowest_frequency, 12)
3.14159265359
)")
      .def_readonly("eta", &WellResult::eta)
      .def_readonly("velocity_ratio", &WellResult::velocity_ratio)
      .def_readonly("inelasticity", &WellResult::inelasticity)
      .def_readonly("half_period", &WellResult::half_period)
      .def_readonly("lowest_frequency", &WellResult::lowest_frequency)
      .def_readonly("cm_weight", &WellResult::cm_weight);
  m.def(
      "soft_wall",
      [](const Chain& c, double zeta, double velocity) {
        validate(c);
        SoftWallOptions o;
        o.zeta = zeta;
        o.velocity = velocity;
        py::gil_scoped_release release;
        return run_soft_wall(c, spectrum(c), o);
      },
      py::arg("chain"), py::arg("zeta"), py::arg("velocity") = 1.0,
      R"(The exact one-sided soft wall: force -zeta x_1 while x_1 < 0 (piecewise harmonic).

>>> r = restitution.soft_wall(restitution.homogeneous(30), zeta=1e4)
>>> r.contacts == restitution.hard_wall(restitution.homogeneous(30)).collisions
True
)");
  m.def(
      "harmonic_well",
      [](const Chain& c, double zeta) {
        validate(c);
        py::gil_scoped_release release;
        return run_harmonic_well(c, spectrum(c), zeta);
      },
      py::arg("chain"), py::arg("zeta"),
      R"(The harmonic well H_I = zeta x_1^2 / 2 of the paper's Sec. V, solved exactly.

>>> restitution.harmonic_well(restitution.homogeneous(30), 1e-5).inelasticity < 1e-8
True
)");
  m.def(
      "perturbative_inelasticity",
      [](const Chain& c, double zeta) { return perturbative_inelasticity(c, spectrum(c), zeta); },
      py::arg("chain"), py::arg("zeta"),
      R"(1 - eta from the paper's perturbation theory, Eq. 20, from the chain's spectrum.

>>> eq20 = restitution.perturbative_inelasticity(restitution.homogeneous(1000), 1e-6)
>>> round(eq20 / restitution.asymptotic_inelasticity(1000, 1.0, 1e-6), 3)  # pi^4 / 30, not 1
3.247
)");
  m.def("asymptotic_inelasticity", &asymptotic_inelasticity, py::arg("n"), py::arg("k"),
        py::arg("zeta"),
        R"(Eq. 21 as printed, 2 zeta^2 n^2 / (3 pi^4 k^2) (homogeneous chain, n -> infinity).

>>> x = restitution.asymptotic_inelasticity(100, 1.0, 1e-3)
>>> round(x / (2 * 1e-6 * 100**2 / (3 * 3.141592653589793**4)), 12)
1.0
)");

  // ---- molecular dynamics ----
  py::class_<MdResult>(m, "MdResult", R"(A molecular-dynamics run's outcome.

>>> r = restitution.md(restitution.homogeneous(2), integrator="velocity-verlet")
>>> r.collisions, r.stop_reason
(2, 'receded')
)")
      .def_readonly("n", &MdResult::n)
      .def_readonly("eta", &MdResult::eta)
      .def_readonly("velocity_ratio", &MdResult::velocity_ratio)
      .def_readonly("collisions", &MdResult::collisions)
      .def_readonly("contact_time", &MdResult::contact_time)
      .def_readonly("energy_drift", &MdResult::energy_drift)
      .def_readonly("steps", &MdResult::steps)
      .def_readonly("end_time", &MdResult::end_time)
      .def_readonly("dt", &MdResult::dt)
      .def_property_readonly("stop_reason",
                             [](const MdResult& r) { return std::string(to_string(r.stop_reason)); })
      .def_property_readonly("impact_times", [](const MdResult& r) { return array(r.impact_times); })
      .def_property_readonly("impact_speeds", [](const MdResult& r) { return array(r.impact_speeds); })
      .def("__repr__", [](const MdResult& r) { return repr("MdResult", r); });
  m.def(
      "md",
      [](const Chain& c, const std::string& integrator, double dt, const std::string& wall,
         double zeta, double velocity, const std::string& impact, double duration) {
        validate(c);
        const MdOptions o = md_options(integrator, dt, wall, zeta, velocity, impact, duration);
        py::gil_scoped_release release;
        return run_md(c, o);
      },
      py::arg("chain"), py::arg("integrator") = "velocity-verlet", py::arg("dt") = 0.0,
      py::arg("wall") = "hard", py::arg("zeta") = 0.0, py::arg("velocity") = 1.0,
      py::arg("impact") = "auto", py::arg("duration") = 0.0,
      R"(Molecular dynamics: "euler-cromer" or "velocity-verlet", walls "hard", "soft", "well".
dt = 0: 0.001 sqrt(m_min / k_max), the paper's step.

>>> r = restitution.md(restitution.homogeneous(9, k=8.0), integrator="euler-cromer")
>>> r.collisions, r.energy_drift < 5e-4
(8, True)
)");
}

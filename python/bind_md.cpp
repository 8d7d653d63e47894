// Molecular dynamics (md.hpp).
#include "bind.hpp"
#include "restitution/md.hpp"

namespace restitution::python {

void bind_md(py::module_& m) {
  py::class_<MdResult> cls(m, "MdResult", R"(A molecular-dynamics run's outcome.

>>> r = restitution.md(restitution.homogeneous(2), integrator="velocity-verlet")
>>> r.collisions, r.stop_reason
(2, 'receded')
)");
  bind_fields<MdResult>(cls, [](const MdResult& r) -> const MdResult& { return r; });
  cls.def_property_readonly(
      "impact_rule", [](const MdResult& r) { return std::string(to_string(r.impact_rule)); },
      "str: the wall-crossing rule used");
  m.def(
      "md",
      [](const Chain& c, const std::string& integrator, double dt, const std::string& wall,
         double zeta, double velocity, const std::string& impact, double duration,
         const std::string& bond, double alpha, double beta, double toda_a, double toda_b,
         double epsilon, double hertz_k, const std::string& initial, double temperature,
         std::uint64_t seed) {
        validate(c);
        MdOptions o;
        o.integrator = parse<Integrator>(integrator, "integrator");
        o.wall = parse<WallKind>(wall, "wall");
        o.impact = parse<ImpactRule>(impact, "impact");
        o.dt = dt;
        o.zeta = zeta;
        o.velocity = velocity;
        o.duration = duration;
        o.bond = parse<BondKind>(bond, "bond");
        o.alpha = alpha;
        o.beta = beta;
        o.toda_a = toda_a;
        o.toda_b = toda_b;
        o.epsilon = epsilon;
        o.hertz_k = hertz_k;
        if (initial != "cold" && initial != "thermal")
          throw InputError("initial", "must be cold or thermal, got '" + initial + "'");
        o.thermal = initial == "thermal";
        o.temperature = temperature;
        o.seed = seed;
        PythonInterrupt interrupt;
        MdResult r;
        {
          py::gil_scoped_release release;
          r = md(c, o, &interrupt);
        }
        interrupt.raise_if_interrupted();
        warn_if_not_final(r.stop_reason, "md");
        return r;
      },
      py::arg("chain"), py::arg("integrator") = "velocity-verlet", py::arg("dt") = 0.0,
      py::arg("wall") = "hard", py::arg("zeta") = 0.0, py::arg("velocity") = 1.0,
      py::arg("impact") = "auto", py::arg("duration") = 0.0, py::arg("bond") = "harmonic",
      py::arg("alpha") = 0.0, py::arg("beta") = 0.0, py::arg("toda_a") = 0.0,
      py::arg("toda_b") = 0.0, py::arg("epsilon") = 0.0, py::arg("hertz_k") = 0.0,
      py::arg("initial") = "cold", py::arg("temperature") = 0.0, py::arg("seed") = 1,
      docstring(
          "Molecular dynamics of the chain in particle coordinates (paper Sec. II).",
          OptionGroup::md,
          {"integrator", "dt", "wall", "zeta", "velocity", "impact", "duration", "bond", "alpha",
           "beta", "toda-a", "toda-b", "epsilon", "hertz-k"},
          R"(>>> r = restitution.md(restitution.homogeneous(9, k=8.0), integrator="euler-cromer")
>>> r.collisions, r.energy_drift < 5e-4
(8, True)
>>> h = restitution.md(restitution.homogeneous(20), integrator="yoshida4", bond="hertz")
>>> round(h.eta, 6), h.stop_reason
(0.840515, 'receded')
)")
          .c_str());
}

}  // namespace restitution::python

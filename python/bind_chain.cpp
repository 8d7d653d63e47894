// Chains: the Chain class, the presets and chain files (chain.hpp, chain_file.hpp).
#include "bind.hpp"
#include "restitution/chain.hpp"
#include "restitution/chain_file.hpp"
#include "restitution/collide.hpp"

namespace restitution::python {

void bind_chain(py::module_& m) {
  py::class_<Chain> chain(m, "Chain",
                          R"(A harmonic chain: masses m_i (wall side first), springs k_i.

>>> c = restitution.Chain(springs=[1.0, 2.0], masses=[1.0, 1.0, 2.0])
>>> c.size(), c.total_mass()
(3, 4.0)
)");
  chain
      .def(py::init([](std::vector<double> springs, std::optional<std::vector<double>> masses,
                       double spacing) {
             Chain c;
             c.springs = std::move(springs);
             c.masses =
                 masses ? std::move(*masses) : std::vector<double>(c.springs.size() + 1, 1.0);
             c.spacing = spacing;
             c.name = "custom(n=" + std::to_string(c.masses.size()) + ")";
             validate(c);
             return c;
           }),
           py::arg("springs"), py::arg("masses") = py::none(), py::arg("spacing") = 1.0)
      .def_property_readonly(
          "masses",
          [](py::object self) -> py::array_t<double> {
            return view(self.cast<const Chain&>().masses, self);
          },
          "numpy.ndarray: m_i, wall side first (m)")
      .def_property_readonly(
          "springs",
          [](py::object self) -> py::array_t<double> {
            return view(self.cast<const Chain&>().springs, self);
          },
          "numpy.ndarray: k_i, spring i joins particles i and i+1 (m/t0^2)")
      .def_readonly("spacing", &Chain::spacing, "float: a, equilibrium spacing (a)")
      .def_readonly("name", &Chain::name, "str: how the chain was made")
      .def("size", &Chain::size, "Number of particles n.")
      .def("total_mass", &Chain::total_mass, "M = sum m_i.")
      .def("homogeneous", &Chain::homogeneous, "Equal masses and springs (closed-form spectrum).")
      .def("reversed", &reversed,
           "The mirror image: the last particle first (masses and springs reversed), the chain "
           "seen from its other end; collide's default chain b.")
      .def("__len__", &Chain::size)
      .def("__repr__", [](const Chain& c) { return "<Chain " + c.name + ">"; })
      // A value: equal when every field is (bit for bit), so unhashable, and picklable, so that
      // a process pool can take chains (the state is validated on the way back in).
      .def(
          "__eq__",
          [](const Chain& a, const py::object& b) {
            if (!py::isinstance<Chain>(b)) return false;
            const Chain& c = b.cast<const Chain&>();
            return a.masses == c.masses && a.springs == c.springs && a.spacing == c.spacing &&
                   a.name == c.name;
          },
          py::is_operator())
      .def(py::pickle(
          [](const Chain& c) { return py::make_tuple(c.masses, c.springs, c.spacing, c.name); },
          [](const py::tuple& t) {
            if (t.size() != 4) throw InputError("pickle", "a Chain's state has 4 fields");
            Chain c;
            c.masses = t[0].cast<std::vector<double>>();
            c.springs = t[1].cast<std::vector<double>>();
            c.spacing = t[2].cast<double>();
            c.name = t[3].cast<std::string>();
            validate(c);
            return c;
          }));
  chain.attr("__hash__") = py::none();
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
  m.def(
      "chain_from_json", [](const std::string& text) { return chain_from_json(text, "json"); },
      py::arg("text"), R"(A chain from the CLI's chain-file JSON.

>>> restitution.chain_from_json('{"springs": [1, 1]}').size()
3
)");
}

}  // namespace restitution::python

// The Python module `restitution`: the library's chains, spectra, hard and soft walls, MD and
// perturbation theory for notebooks. Names are the C++ names; keywords are the CLI's options
// ('_' for '-'); result attributes and their docs come from the result schema. Mode indices are
// 1-based here, as on the CLI and in the paper (1 = c.m. mode). Bad input raises ValueError with
// the field's name, as the CLI's one-line errors do.
#include "bind.hpp"
#include "restitution/errors.hpp"
#include "restitution/version.hpp"

namespace restitution::python {

std::string docstring(const std::string& summary, OptionGroup group,
                      const std::vector<std::string>& names, const std::string& example) {
  std::string doc = summary + "\n\nParameters:\n";
  for (const std::string& name : names) {
    std::string keyword = name;
    for (char& c : keyword) c = c == '-' ? '_' : c;
    doc += "  " + keyword + ": " + option_help(group, name) + "\n";
  }
  return doc + "\n" + example;
}

bool PythonInterrupt::poll(double time) {
  if (raised_) return false;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return true;
  last_ = now;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) raised_ = true;  // the exception stays set for the caller
  if (!raised_ && !progress_.is_none()) {
    try {
      progress_(impacts_, time);
    } catch (py::error_already_set& e) {
      e.restore();  // set again for raise_if_interrupted()
      raised_ = true;
    }
  }
  return !raised_;
}

Spectrum interruptible_spectrum(const Chain& chain, SpectrumSolver solver,
                                PythonInterrupt& interrupt) {
  try {
    return spectrum(chain, solver, interrupt.spectrum_callback());
  } catch (const Interrupted&) {
    py::gil_scoped_acquire gil;
    throw py::error_already_set();
  }
}

Spectrum chosen_spectrum(const Chain& chain, const py::object& given, SpectrumSolver solver,
                         PythonInterrupt& interrupt) {
  if (given.is_none()) {
    py::gil_scoped_release release;
    return interruptible_spectrum(chain, solver, interrupt);
  }
  if (!py::isinstance<Spectrum>(given))
    throw py::type_error("spectrum: a restitution.Spectrum (restitution.spectrum(chain)), not " +
                         py::str(given.get_type().attr("__name__")).cast<std::string>());
  Spectrum s = given.cast<Spectrum>();
  check_spectrum(chain, s);
  return s;
}

namespace {
PyObject* not_final_warning = nullptr;
}

void warn_if_not_final(StopReason reason, const char* what) {
  if (is_final(reason) || reason == StopReason::interrupted) return;
  const std::string message = std::string(what) + " stopped (" + to_string(reason) +
                              ") before the interaction was proved over; eta is not final";
  if (PyErr_WarnEx(not_final_warning, message.c_str(), 2) != 0) throw py::error_already_set();
}

}  // namespace restitution::python

PYBIND11_MODULE(_core, m) {
  using namespace restitution;
  using namespace restitution::python;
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
    } catch (const py::cast_error& e) {  // an argument of the wrong type deep in a call
      PyErr_SetString(PyExc_TypeError, e.what());
    }
  });
  not_final_warning =
      PyErr_NewExceptionWithDoc("restitution.NotFinalWarning",
                                "A run stopped before its end was proved (stop_reason says why).",
                                PyExc_RuntimeWarning, nullptr);
  m.attr("NotFinalWarning") = py::handle(not_final_warning);
  bind_chain(m);
  bind_spectrum(m);
  bind_hard_wall(m);
  bind_soft_wall(m);
  bind_md(m);
  bind_collide(m);
  bind_sweep(m);
  bind_points(m);
}

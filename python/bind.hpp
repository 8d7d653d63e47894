#pragma once
// Shared by the binding files of the Python module: numpy arrays from vectors, result classes
// whose attributes and docs come from the result schema (schema.hpp), and docstrings whose
// parameter lists come from the option descriptions.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <string>
#include <vector>

#include "restitution/errors.hpp"
#include "restitution/observer.hpp"
#include "restitution/schema.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/threads.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution::python {

namespace py = pybind11;

inline py::array_t<double> array(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

inline py::array_t<double> matrix(const std::vector<std::vector<double>>& rows,
                                  std::size_t columns) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(columns)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < columns; ++j)
      m(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = rows[i][j];
  return a;
}

// "doc (unit)" for a result field.
template <class R>
std::string field_doc(const Field<R>& f) {
  return *f.unit ? std::string(f.doc) + " (" + f.unit + ")" : std::string(f.doc);
}

// Every field of R as a read-only attribute of the Python class of Holder, which reaches its R
// through `get` (R itself, or a member). Arrays come back as numpy arrays, stop reasons by name.
template <class R, class Holder, class Get>
void bind_fields(py::class_<Holder>& cls, Get get) {
  for (const Field<R>& f : fields<R>()) {
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(std::declval<R>().*member)>;
          auto getter = [get, member](const Holder& h) {
            const T& v = get(h).*member;
            py::object out;
            if constexpr (std::is_same_v<T, StopReason>) {
              out = py::str(to_string(v));
            } else if constexpr (std::is_same_v<T, std::vector<double>>) {
              out = array(v);
            } else {
              out = py::cast(v);
            }
            return out;
          };
          cls.def_property_readonly(f.name, getter, field_doc(f).c_str());
        },
        f.member);
  }
  cls.def(
      "to_dict",
      [get](const Holder& h) {
        py::dict d;
        for (const Field<R>& f : fields<R>()) {
          if (!f.is_array()) d[f.name] = py::getattr(py::cast(h), f.name);
        }
        return d;
      },
      "The scalar fields, with the keys of the CLI's --json.");
}

// A docstring: the summary, then "Parameters" from the option descriptions (CLI names with '_'
// for '-'), then the example.
std::string docstring(const std::string& summary, OptionGroup group,
                      const std::vector<std::string>& names, const std::string& example);

// threads=: the most threads for the duration of one call (0: the default), restored after.
class ThreadScope {
 public:
  explicit ThreadScope(int threads) : saved_(max_threads()) {
    if (threads < 0) throw InputError("threads", "must be 0 (automatic) or positive");
    set_max_threads(threads);
  }
  ~ThreadScope() { set_max_threads(saved_); }
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int saved_;
};

// Ctrl-C during a long call: the call runs without the GIL, so Python's own handler cannot run;
// every 0.1 s this observer takes the GIL and runs the pending signal handlers. When one raises
// (KeyboardInterrupt), the run stops (StopReason::interrupted) and raise_if_interrupted(), called
// with the GIL once the run returned, lets that exception propagate. It also serves the spectrum
// solver (spectrum_callback).
class PythonInterrupt : public Observer {
 public:
  bool keep_going(const State&) override { return poll(); }
  SpectrumProgress spectrum_callback() {
    return [this](const char*, std::size_t, std::size_t) { return poll(); };
  }
  void raise_if_interrupted() const {
    if (raised_) throw py::error_already_set();
  }

 private:
  bool poll();
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  bool raised_ = false;
};

// The spectrum of a chain, interruptible by Ctrl-C (the caller has released the GIL).
Spectrum interruptible_spectrum(const Chain& chain, SpectrumSolver solver,
                                PythonInterrupt& interrupt);

// A result that is not final (stopped before its end was proved): a NotFinalWarning, which the
// caller can turn into an error with the warnings module (the CLI's exit code 3).
void warn_if_not_final(StopReason reason, const char* what);

// Parses an enum's name, naming the Python keyword in the error.
template <NamedEnum E>
E parse(const std::string& text, const char* keyword) {
  return from_string<E>(text, keyword);
}

void bind_chain(py::module_& m);
void bind_spectrum(py::module_& m);
void bind_hard_wall(py::module_& m);
void bind_soft_wall(py::module_& m);
void bind_md(py::module_& m);

}  // namespace restitution::python

#pragma once
// Shared by the binding files of the Python module: numpy views of vectors, result classes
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

// A read-only numpy view of data that `owner` (a Python object) keeps alive: no copy, and the
// array's base is the owner, so the data outlive neither.
inline py::array_t<double> view(const double* data, std::vector<py::ssize_t> shape,
                                py::handle owner) {
  std::vector<py::ssize_t> strides(shape.size(), static_cast<py::ssize_t>(sizeof(double)));
  for (std::size_t i = shape.size(); i-- > 1;) strides[i - 1] = strides[i] * shape[i];
  py::array_t<double> a(shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
inline py::array_t<double> view(const std::vector<double>& v, py::handle owner) {
  return view(v.data(), {static_cast<py::ssize_t>(v.size())}, owner);
}

// Rows of equal length, row after row in one vector (what a view needs).
inline std::vector<double> flatten(const std::vector<std::vector<double>>& rows) {
  std::vector<double> flat;
  flat.reserve(rows.empty() ? 0 : rows.size() * rows.front().size());
  for (const auto& row : rows) flat.insert(flat.end(), row.begin(), row.end());
  return flat;
}

// Two doubles are the same value: equal, or both NaN (a result compares equal to its copy).
inline bool same(double a, double b) {
  return a == b || (a != a && b != b);
}
inline bool same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}

// A result's fields as a dict (arrays as lists, stop reasons by name), and back: its pickle state.
template <class R>
py::dict result_state(const R& r) {
  py::dict d;
  for (const Field<R>& f : fields<R>()) {
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(r.*member)>;
          if constexpr (std::is_same_v<T, StopReason>)
            d[f.name] = std::string(to_string(r.*member));
          else
            d[f.name] = py::cast(r.*member);
        },
        f.member);
  }
  return d;
}
template <class R>
R result_from_state(const py::dict& d) {
  R r;
  for (const Field<R>& f : fields<R>()) {
    if (!d.contains(f.name)) throw InputError("pickle", std::string("no field ") + f.name);
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(r.*member)>;
          if constexpr (std::is_same_v<T, StopReason>)
            r.*member = from_string<StopReason>(d[f.name].template cast<std::string>(), "pickle");
          else
            r.*member = d[f.name].template cast<T>();
        },
        f.member);
  }
  return r;
}
template <class R>
bool same_result(const R& a, const R& b) {
  for (const Field<R>& f : fields<R>()) {
    const bool equal = std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(a.*member)>;
          if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::vector<double>>)
            return same(a.*member, b.*member);
          else
            return a.*member == b.*member;
        },
        f.member);
    if (!equal) return false;
  }
  return true;
}

// "doc (unit)" for a result field.
template <class R>
std::string field_doc(const Field<R>& f) {
  return *f.unit ? std::string(f.doc) + " (" + f.unit + ")" : std::string(f.doc);
}

// Every field of R as a read-only attribute of the Python class of Holder, which reaches its R
// through `get` (R itself, or a member). Arrays come back as read-only numpy views of the
// result's own memory (no copy on any access), stop reasons by name; to_dict() has the scalars.
// When Holder is R itself, the class also gets __eq__, __repr__ and pickling from the fields.
template <class R, class Holder, class Get>
void bind_fields(py::class_<Holder>& cls, Get get) {
  for (const Field<R>& f : fields<R>()) {
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(std::declval<R>().*member)>;
          // Typed getters and "type: doc" docstrings, so that stubgen writes real types.
          const char* type = "float";
          if constexpr (std::is_same_v<T, StopReason>) type = "str";
          if constexpr (std::is_same_v<T, std::size_t>) type = "int";
          if constexpr (std::is_same_v<T, std::vector<double>>) type = "numpy.ndarray";
          const std::string doc = std::string(type) + ": " + field_doc(f);
          if constexpr (std::is_same_v<T, StopReason>) {
            cls.def_property_readonly(
                f.name,
                [get, member](const Holder& h) { return std::string(to_string(get(h).*member)); },
                doc.c_str());
          } else if constexpr (std::is_same_v<T, std::vector<double>>) {
            cls.def_property_readonly(
                f.name,
                [get, member](py::object self) -> py::array_t<double> {
                  return view(get(self.cast<const Holder&>()).*member, self);
                },
                doc.c_str());
          } else {
            cls.def_property_readonly(
                f.name, [get, member](const Holder& h) -> T { return get(h).*member; },
                doc.c_str());
          }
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
  if constexpr (std::is_same_v<Holder, R>) {
    cls.attr("__hash__") = py::none();  // results are values that compare by content
    cls.def(
           "__eq__",
           [](const R& a, const py::object& b) {
             return py::isinstance<R>(b) && same_result(a, b.cast<const R&>());
           },
           py::is_operator())
        .def(py::pickle([](const R& r) { return result_state(r); },
                        [](const py::dict& d) { return result_from_state<R>(d); }))
        .def("__repr__", [](py::object self) {
          std::string text = "<" + py::str(self.get_type().attr("__name__")).cast<std::string>();
          for (const Field<R>& f : fields<R>())
            if (f.summary && !f.is_array())
              text += std::string(" ") + f.name + "=" +
                      py::repr(self.attr(f.name)).template cast<std::string>();
          return text + ">";
        });
  }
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
  // progress: None, or a callable progress(impacts, time) called with the GIL at most every
  // 0.1 s of the run (time in t0); an exception it raises stops the run and propagates.
  explicit PythonInterrupt(py::object progress = py::none()) : progress_(std::move(progress)) {}
  void on_impact(const ImpactEvent&, const State&) override { ++impacts_; }
  bool keep_going(const State& state) override { return poll(state.time()); }
  // Between the runs of a loop of short runs (the caller has released the GIL): false once a
  // signal handler raised, as keep_going.
  bool between_runs() { return poll(0.0); }
  SpectrumProgress spectrum_callback() {
    return [this](const char*, std::size_t, std::size_t) { return poll(0.0); };
  }
  void raise_if_interrupted() const {
    if (raised_) throw py::error_already_set();
  }
  // The last call, at the end of the run (with the GIL).
  void finish(double time) {
    if (!progress_.is_none() && !raised_) progress_(impacts_, time);
  }

 private:
  bool poll(double time);
  py::object progress_;
  std::size_t impacts_ = 0;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  bool raised_ = false;
};

// The spectrum of a chain, interruptible by Ctrl-C (the caller has released the GIL).
Spectrum interruptible_spectrum(const Chain& chain, SpectrumSolver solver,
                                PythonInterrupt& interrupt);

// A result that is not final (stopped before its end was proved): a NotFinalWarning, which the
// caller can turn into an error with the warnings module (the CLI's exit code 3).
void warn_if_not_final(StopReason reason, const char* what);

// spectrum=: None (computed here, interruptible) or a Spectrum of this chain, reused.
Spectrum chosen_spectrum(const Chain& chain, const py::object& given, SpectrumSolver solver,
                         PythonInterrupt& interrupt);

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
void bind_collide(py::module_& m);
void bind_sweep(py::module_& m);
void bind_points(py::module_& m);

}  // namespace restitution::python

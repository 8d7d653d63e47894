// restitution.sweep() and restitution.Store: the library's sweep (src/sweep/runner.hpp) on
// local threads, and a store's rows as numpy structured arrays.
#include <chrono>
#include <cmath>
#include <memory>

#include "bind.hpp"
#include "restitution/errors.hpp"
#include "restitution/threads.hpp"
#include "sweep/report.hpp"
#include "sweep/runner.hpp"

namespace restitution::python {
namespace {

// A spec given as a dict (the TOML structure) or as a path to a TOML or JSON file.
sweep::Spec spec_from(const py::object& spec) {
  if (py::isinstance<py::dict>(spec)) {
    const std::string text = py::module_::import("json").attr("dumps")(spec).cast<std::string>();
    return sweep::parse_spec(text, true);
  }
  const py::object os = py::module_::import("os");
  if (py::isinstance<py::str>(spec) || py::isinstance(spec, os.attr("PathLike")))
    return sweep::read_spec(os.attr("fspath")(spec).cast<std::string>());
  throw py::type_error("spec: a dict (the spec's structure) or a path to a TOML/JSON file, not " +
                       py::str(spec.get_type().attr("__name__")).cast<std::string>());
}

std::string path_from(const py::object& path, const char* field) {
  const py::object os = py::module_::import("os");
  if (!py::isinstance<py::str>(path) && !py::isinstance(path, os.attr("PathLike")))
    throw py::type_error(std::string(field) + ": a path (str or os.PathLike)");
  return os.attr("fspath")(path).cast<std::string>();
}

// A column of JSON values as a numpy array: int64 when all are integers, float64 when all are
// numbers (NaN where absent), bool, str, else object.
py::array column(const std::vector<nlohmann::json>& values) {
  const py::module_ np = py::module_::import("numpy");
  bool ints = true, numbers = true, bools = true, strings = true;
  for (const nlohmann::json& v : values) {
    ints = ints && v.is_number_integer();
    numbers = numbers && (v.is_number() || v.is_null());
    bools = bools && v.is_boolean();
    strings = strings && v.is_string();
  }
  py::list items;
  for (const nlohmann::json& v : values) {
    if (v.is_null()) {
      items.append(numbers ? py::object(py::float_(NAN)) : py::object(py::none()));
    } else if (v.is_number_integer()) {
      items.append(py::int_(v.get<long long>()));
    } else if (v.is_number()) {
      items.append(py::float_(v.get<double>()));
    } else if (v.is_boolean()) {
      items.append(py::bool_(v.get<bool>()));
    } else if (v.is_string()) {
      items.append(py::str(v.get<std::string>()));
    } else {
      items.append(py::str(v.dump()));
    }
  }
  const char* dtype = values.empty() ? "float64"
                      : ints         ? "int64"
                      : numbers      ? "float64"
                      : bools        ? "bool"
                      : strings      ? "str"
                                     : "object";
  return np.attr("asarray")(items, py::arg("dtype") = dtype);
}

py::array structured(const std::vector<std::string>& names,
                     const std::vector<std::vector<nlohmann::json>>& columns, std::size_t rows) {
  const py::module_ np = py::module_::import("numpy");
  std::vector<py::array> arrays;
  py::list dtype;
  for (std::size_t i = 0; i < names.size(); ++i) {
    arrays.push_back(column(columns[i]));
    dtype.append(py::make_tuple(names[i], arrays.back().attr("dtype")));
  }
  py::array out = np.attr("empty")(rows, py::arg("dtype") = dtype);
  for (std::size_t i = 0; i < names.size(); ++i) out[py::str(names[i])] = arrays[i];
  return out;
}

class PyStore {
 public:
  explicit PyStore(const py::object& path) : path_(path_from(path, "path")) {
    const sweep::Store check(path_, true, "path");  // a store, or ValueError now
  }
  const std::string& path() const { return path_; }

  std::size_t size() const { return sweep::Store(path_, true, "path").count(); }

  py::dict counts() const {
    const sweep::Store s(path_, true, "path");
    py::dict d;
    d["done"] = s.count("done");
    d["failed"] = s.count("failed");
    return d;
  }

  // The rows as one structured array: hash, status, the varying options, the keys.
  py::array to_numpy(const std::vector<std::string>& keys, bool done_only) const {
    std::vector<sweep::StoredPoint> points;
    {
      py::gil_scoped_release release;
      const sweep::Store s(path_, true, "path");
      points = sweep::stored_points(s);
    }
    if (done_only)
      points.erase(std::remove_if(points.begin(), points.end(),
                                  [](const sweep::StoredPoint& p) { return p.status != "done"; }),
                   points.end());
    const std::vector<std::string> vary = sweep::varying_options(points);
    std::vector<std::string> names{"hash", "status"};
    names.insert(names.end(), vary.begin(), vary.end());
    for (const std::string& k : keys) {
      if (std::find(names.begin(), names.end(), k) != names.end())
        throw InputError("keys", "'" + k + "' is also an option's column");
      names.push_back(k);
    }
    std::vector<std::vector<nlohmann::json>> columns(names.size());
    for (const sweep::StoredPoint& p : points) {
      columns[0].emplace_back(p.hash);
      columns[1].emplace_back(p.status);
      std::size_t c = 2;
      for (const std::string& k : vary)
        columns[c++].push_back(p.options.contains(k) ? p.options[k] : nlohmann::json());
      for (const std::string& k : keys) columns[c++].push_back(sweep::result_value(p.result, k));
    }
    return structured(names, columns, points.size());
  }

  py::array summary(const std::vector<std::string>& group_by, const std::string& key) const {
    std::vector<sweep::GroupSummary> groups;
    {
      py::gil_scoped_release release;
      const sweep::Store s(path_, true, "path");
      groups = sweep::summarize_store(s, group_by, key);
    }
    std::vector<std::string> names = group_by;
    for (const char* stat : {"count", "mean", "std", "sem", "min", "max", "q05", "q50", "q95"})
      names.emplace_back(stat);
    std::vector<std::vector<nlohmann::json>> columns(names.size());
    for (const sweep::GroupSummary& g : groups) {
      std::size_t c = 0;
      for (const nlohmann::json& v : g.group) columns[c++].push_back(v);
      const Summary& s = g.stats;
      columns[c++].emplace_back(s.count);
      for (double v : {s.mean, s.std, s.sem, s.min, s.max, s.q05, s.q50, s.q95})
        columns[c++].emplace_back(v);
    }
    return structured(names, columns, groups.size());
  }

 private:
  std::string path_;
};

PyStore run_sweep(const py::object& spec_arg, const py::object& store_arg,
                  const py::object& workers_arg, bool retry_failed, const py::object& progress) {
  sweep::Spec spec = spec_from(spec_arg);
  const std::string store_path = path_from(store_arg, "store");
  unsigned workers = 0;
  if (workers_arg.is_none()) {
    workers = static_cast<unsigned>(free_cores());
  } else {
    const long w = workers_arg.cast<long>();
    if (w < 1 || w > 4096) throw InputError("workers", "must be 1..4096, got " + std::to_string(w));
    workers = static_cast<unsigned>(w);
  }
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::type_error("progress: a callable progress(done, total, failed), or None");
  bool raised = false;
  sweep::SweepHooks hooks;
  hooks.progress_line = false;
  auto last = std::chrono::steady_clock::now();
  // Ctrl-C: the plan stops, or the running points finish and are stored; then it raises.
  // (Called on this thread only: Python sees signals on the main thread.)
  hooks.should_stop = [&] {
    const auto now = std::chrono::steady_clock::now();
    if (raised || now - last < std::chrono::milliseconds(100)) return raised;
    last = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) raised = true;
    return raised;
  };
  hooks.on_progress = [&](const sweep::SweepCounts& c) {
    if (progress.is_none() || raised) return;
    py::gil_scoped_acquire gil;
    try {
      progress(c.skipped + c.done + c.failed, c.total, c.failed);
    } catch (py::error_already_set& e) {
      e.restore();
      raised = true;
    }
  };
  try {
    py::gil_scoped_release release;
    // Locked before the plan when the store exists (a second sweep is refused at once).
    std::unique_ptr<sweep::Store> store = sweep::open_run_store(store_path, "store", false);
    sweep::SweepPlan plan = sweep::plan_sweep(std::move(spec), workers, 0, 1, hooks.should_stop);
    if (!store) store = sweep::open_run_store(store_path, "store", true);
    sweep::record_sweep_meta(*store, plan);
    const std::vector<sweep::PlannedPoint> todo = sweep::pending_points(plan, *store, retry_failed);
    sweep::run_local(plan, todo, *store, workers, hooks, plan.points.size() - todo.size());
  } catch (const Interrupted&) {
    if (!raised) throw;  // (the KeyboardInterrupt is set when raised)
  }
  if (raised) throw py::error_already_set();
  return PyStore(store_arg);
}

}  // namespace

void bind_sweep(py::module_& m) {
  py::class_<PyStore>(m, "Store",
                      "A sweep's SQLite store (restitution sweep ... --store FILE), read-only.\n\n"
                      "Example: s = rs.Store('disorder.sqlite'); "
                      "s.to_numpy(['eta', 'collisions'])['eta'].mean(); "
                      "s.summary(['n'], key='eta')")
      .def(py::init<const py::object&>(), py::arg("path"))
      .def_property_readonly("path", &PyStore::path, "The file")
      .def("__len__", &PyStore::size, "The number of rows (done and failed)")
      .def("counts", &PyStore::counts, "{'done': ..., 'failed': ...}")
      .def("to_numpy", &PyStore::to_numpy, py::arg("keys") = std::vector<std::string>{"eta"},
           py::arg("done_only") = true,
           "The rows as a structured array: hash, status, the options that vary across the\n"
           "store, then the result keys ('a/b' for nested ones; NaN or None where absent).")
      .def("summary", &PyStore::summary, py::arg("group_by") = std::vector<std::string>{},
           py::arg("key") = "eta",
           "Per group of the options group_by, the statistics of a result key over the done\n"
           "rows: count, mean, std (n - 1), sem, min, max, q05, q50, q95 (numpy's linear\n"
           "quantiles), as a structured array.")
      .def("__repr__", [](const PyStore& s) { return "restitution.Store('" + s.path() + "')"; });
  m.def("sweep", &run_sweep, py::arg("spec"), py::arg("store"), py::arg("workers") = py::none(),
        py::arg("retry_failed") = false, py::arg("progress") = py::none(),
        "Runs a sweep into a SQLite store and returns it as a Store: the same as\n"
        "`restitution sweep SPEC --store FILE --workers N` (one solver per thread; rerunning\n"
        "resumes). spec: a dict with the spec's structure ({'solver': 'hard', 'options':\n"
        "{'n': [100, 1000], 'seed': '1:100'}}) or a path to a TOML or JSON spec. workers:\n"
        "default the cores not busy now. progress(done, total, failed): called about twice a\n"
        "second. Ctrl-C stops it after the running points (they are stored).\n\n"
        "Example: rs.sweep({'solver': 'hard', 'options': {'n': 20, 'seed': '1:10', 'preset':\n"
        "'random'}}, store='s.sqlite', workers=2).summary()");
}

}  // namespace restitution::python

// The solver table (points.hpp) in Python: restitution.solvers() lists it, and
// restitution.run_point(solver, **options) runs one point of any solver through it: the same
// fields, checks and JSON document as `restitution <solver> --json` and a sweep's stored result.
#include <memory>

#include "bind.hpp"
#include "restitution/errors.hpp"
#include "restitution/points.hpp"
#include "restitution/threads.hpp"

namespace restitution::python {
namespace {

py::object from_json(const nlohmann::json& v) {
  return py::module_::import("json").attr("loads")(v.dump());
}

nlohmann::json to_json(const py::handle& v, const std::string& key) {
  if (v.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) {
    try {
      return v.cast<long long>();
    } catch (const py::cast_error&) {
      throw InputError(key, "out of range: " + py::repr(v).cast<std::string>());
    }
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  const py::object os = py::module_::import("os");
  if (py::isinstance(v, os.attr("PathLike"))) return os.attr("fspath")(v).cast<std::string>();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    nlohmann::json list = nlohmann::json::array();
    for (const py::handle& item : v) list.push_back(to_json(item, key));
    return list;
  }
  throw py::type_error(key + ": a number, string, bool, path or list, not " +
                       py::str(v.get_type().attr("__name__")).cast<std::string>());
}

const char* type_name(FieldType t) {
  switch (t) {
    case FieldType::number:
      return "number";
    case FieldType::count:
      return "count";
    case FieldType::text:
      return "text";
    case FieldType::flag:
      return "flag";
    case FieldType::list:
      return "list";
  }
  return "text";
}

}  // namespace

void bind_points(py::module_& m) {
  m.def(
      "solvers",
      [] {
        py::list out;
        for (const Solver& s : solvers()) {
          py::list fields;
          for (const PointField& f : s.fields) {
            py::dict d;
            d["name"] = f.name;
            d["keyword"] = [&] {
              std::string k = f.name;
              for (char& c : k) c = c == '-' ? '_' : c;
              return k;
            }();
            d["type"] = type_name(f.type);
            d["default"] = from_json(f.fallback);
            d["choices"] = f.choices;
            d["identity"] = f.role == FieldRole::physics;
            d["run"] = f.role == FieldRole::run;
            d["help"] = s.help(f);
            fields.append(d);
          }
          py::dict d;
          d["name"] = s.name;
          d["summary"] = s.summary;
          d["sweeps"] = s.sweeps;
          d["checkpoints"] = s.checkpoints;
          d["fields"] = fields;
          out.append(d);
        }
        return out;
      },
      R"(The solver table: one dict per solver (name, summary, sweeps, checkpoints, fields), each
field a dict (name, keyword, type, default, choices, identity, run, help): the options that
`restitution <solver> --help`, sweep specs and run_point() accept.

>>> [s["name"] for s in restitution.solvers()]
['hard', 'md', 'soft', 'collide', 'spectrum']
)");
  m.def(
      "run_point",
      [](const std::string& name, const py::kwargs& options) {
        const Solver& s = solver(name);
        nlohmann::json given = nlohmann::json::object();
        for (const auto& [key, value] : options) {
          std::string field = py::str(key).cast<std::string>();
          for (char& c : field) c = c == '_' ? '-' : c;
          given[field] = to_json(value, field);
        }
        const Point point(s, given, /*allow_run_fields=*/true);
        // threads= caps this call's threads, as the CLI's --threads caps a run's.
        const ThreadScope scope(point.options().is_null("threads")
                                    ? max_threads()
                                    : static_cast<int>(point.options().count("threads")));
        PythonInterrupt interrupt;
        RunOutcome outcome;
        {
          py::gil_scoped_release release;
          RunContext ctx;
          ctx.notes = false;
          ctx.observer = [&](const std::string&, double) -> std::unique_ptr<Observer> {
            // (The one interrupt observer, lent to each run: it lives past them.)
            struct Lent : Observer {
              PythonInterrupt& i;
              explicit Lent(PythonInterrupt& x) : i(x) {}
              void on_impact(const ImpactEvent& e, const State& st) override { i.on_impact(e, st); }
              bool keep_going(const State& st) override { return i.keep_going(st); }
            };
            return std::make_unique<Lent>(interrupt);
          };
          ctx.should_stop = [&] { return !interrupt.between_runs(); };
          ctx.spectrum_progress = [&] { return interrupt.spectrum_callback(); };
          outcome = point.run(ctx);
        }
        interrupt.raise_if_interrupted();
        if (outcome.doc.is_null()) throw Interrupted(name);
        warn_if_not_final(outcome.stop_reason, name.c_str());
        return from_json(outcome.doc);
      },
      py::arg("solver"),
      R"(Runs one state point of a solver of the table (solvers()) and returns its JSON document
as a dict: the same fields, checks and result as `restitution <solver> --json` (keywords are the
CLI's options with '_' for '-'; bad input is a ValueError naming the option).

>>> d = restitution.run_point("hard", n=9, k=8)
>>> d["collisions"], round(d["eta"], 6)
(8, 0.908764)
)");
}

}  // namespace restitution::python

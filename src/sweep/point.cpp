#include "point.hpp"

#include <memory>

#include "restitution/errors.hpp"
#include "restitution/threads.hpp"
#include "run/chain_fields.hpp"

namespace restitution::sweep {
namespace {

// A spec's key for a field the solver named (or a key the spec gave that the solver does not
// have): options.<field>, or the whole options.
InputError spec_error(const Solver& s, const InputError& e, const nlohmann::json& given) {
  const std::string& field = e.field();
  if (s.field(field) != nullptr || (given.is_object() && given.contains(field)))
    return InputError("options." + field, e.message());
  return InputError("options", field + ": " + e.message());
}

// One line: control characters as spaces (a message may quote a value from the spec).
std::string line_of(std::string text) {
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return text;
}

// Stops the solver when asked (a sweep's SIGINT, Python's Ctrl-C).
class StopWhenAsked : public Observer {
 public:
  explicit StopWhenAsked(std::function<bool()> should_stop)
      : should_stop_(std::move(should_stop)) {}
  bool keep_going(const State&) override { return !(should_stop_ && should_stop_()); }

 private:
  std::function<bool()> should_stop_;
};

}  // namespace

std::vector<std::string> sweep_solvers() {
  std::vector<std::string> names;
  for (const Solver& s : solvers())
    if (s.sweeps) names.push_back(s.name);
  return names;
}

Point sweep_point(const std::string& name, const nlohmann::json& given) {
  const Solver& s = solver(name);
  if (!s.sweeps) throw InputError("solver", "'" + name + "' is not a solver a sweep runs");
  try {
    return Point(s, given);
  } catch (const InputError& e) {
    throw spec_error(s, e, given);
  }
}

nlohmann::json resolve_point(const std::string& name, const nlohmann::json& given) {
  const Point point = sweep_point(name, given);
  try {
    return point.identity();
  } catch (const InputError& e) {
    throw spec_error(point.solver(), e, given);
  }
}

PointOutcome solve_point(const std::string& name, const nlohmann::json& given,
                         const std::function<bool()>& should_stop) {
  PointOutcome out;
  const int threads_before = max_threads();
  set_max_threads(1);
  struct Restore {
    int threads;
    ~Restore() { set_max_threads(threads); }
  } restore{threads_before};
  RunOutcome run;
  try {
    const Point point = sweep_point(name, given);
    try {
      out.state = point.identity();
      RunContext ctx;
      ctx.notes = false;
      ctx.should_stop = should_stop;
      // (A long spectrum polls too: a sweep stops within a second of its signal.)
      ctx.spectrum_progress = [&] {
        return SpectrumProgress(
            [&](const char*, std::size_t, std::size_t) { return !(should_stop && should_stop()); });
      };
      ctx.observer = [&](const std::string&, double) -> std::unique_ptr<Observer> {
        return std::make_unique<StopWhenAsked>(should_stop);
      };
      run = point.run(ctx);
    } catch (const InputError& e) {
      // (a chain's springs or masses: the preset option that made them is the key)
      const std::string made_by = run::preset_field(point.options(), e.field());
      if (!made_by.empty()) throw InputError("options." + made_by, e.message());
      throw spec_error(point.solver(), e, given);
    }
  } catch (const InputError& e) {
    out.error = line_of(e.what());
    return out;
  } catch (const Interrupted&) {
    out.status = PointOutcome::Status::interrupted;
    return out;
  } catch (const std::exception& e) {
    out.error = line_of(std::string("internal: ") + e.what());
    return out;
  }
  nlohmann::json doc = std::move(run.doc);
  if (run.stop_reason == StopReason::interrupted || !doc.is_object()) {
    out.status = PointOutcome::Status::interrupted;
    return out;
  }
  // The keys about the process rather than the point: threads_used is the most threads any run
  // of this process used so far (a Python process's earlier runs count).
  out.timing = doc.contains("timing") ? doc["timing"] : nlohmann::json::object();
  if (doc.contains("threads_used")) out.timing["threads_used"] = doc["threads_used"];
  for (const char* key : {"timing", "peak_memory_mb", "provenance", "threads_used"}) doc.erase(key);
  out.result = std::move(doc);
  out.status = PointOutcome::Status::done;
  return out;
}

}  // namespace restitution::sweep

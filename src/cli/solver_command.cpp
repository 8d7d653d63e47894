#include "solver_command.hpp"

#include <fmt/core.h>

#include <memory>

#include "output.hpp"
#include "plotting.hpp"
#include "progress.hpp"
#include "provenance.hpp"

namespace restitution::cli {

nlohmann::json given_options(const Solver& solver, const CLI::App& command) {
  nlohmann::json given = nlohmann::json::object();
  for (const CLI::Option* o : command.get_options()) {
    const std::string name = o->get_single_name();
    const PointField* f = solver.field(name);
    if (f == nullptr || o->count() == 0) continue;
    if (f->type == FieldType::flag) {
      given[name] = true;
    } else if (f->type == FieldType::list) {
      given[name] = o->results();
    } else if (!o->results().empty()) {
      given[name] = o->results().front();
    }
  }
  return given;
}

Point parsed_point(const Solver& solver, const CLI::App& command) {
  return Point(solver, given_options(solver, command), /*allow_run_fields=*/true);
}

RunContext cli_context() {
  RunContext ctx;
  ctx.observer = [](const std::string& what, double velocity) -> std::unique_ptr<Observer> {
    return std::make_unique<RunProgress>(what, velocity);
  };
  ctx.spectrum_progress = [] {
    auto line = std::make_shared<SpectrumProgressLine>();
    SpectrumProgress callback = line->callback();
    return SpectrumProgress(
        [line, callback](const char* phase, std::size_t done, std::size_t total) {
          return callback(phase, done, total);
        });
  };
  auto line = std::make_shared<std::unique_ptr<ProgressLine>>();
  ctx.progress = [line](double fraction, const std::string& text) {
    if (!*line) *line = std::make_unique<ProgressLine>("thermal samples");
    (*line)->update(fraction, text);
  };
  ctx.should_stop = [] { return interrupted(); };
  ctx.figure = [](const std::string& script, const std::vector<std::string>& args) {
    return run_script(script, args);
  };
  ctx.csv_comment = provenance_comment();
  ctx.notes = !quiet();
  return ctx;
}

int run_point_command(const Solver& solver, const CLI::App& command, bool json, bool one_line) {
  const Point point = parsed_point(solver, command);
  RunContext ctx = cli_context();
  RunOutcome outcome = point.run(ctx);
  if (outcome.stop_reason == StopReason::interrupted && outcome.doc.is_null())
    return exit_code(StopReason::interrupted, "the samples");
  if (json) {
    outcome.doc["provenance"] = provenance_json();
    // (In a sweep the process is shared by many points: its peak is no point's.)
    outcome.doc["peak_memory_mb"] = quiet() ? nlohmann::json() : nlohmann::json(peak_memory_mb());
    print_json(outcome.doc, one_line);
  } else {
    fmt::print("{}", outcome.summary);
  }
  if (outcome.figure_failed) return 1;
  return exit_code(outcome.stop_reason, outcome.stopped.c_str());
}

}  // namespace restitution::cli

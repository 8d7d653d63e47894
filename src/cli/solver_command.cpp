#include "solver_command.hpp"

#include <fmt/core.h>

#include <deque>
#include <iostream>
#include <memory>

#include "output.hpp"
#include "plotting.hpp"
#include "progress.hpp"
#include "provenance.hpp"
#include "restitution/errors.hpp"
#include "restitution/schema.hpp"
#include "restitution/threads.hpp"
#include "run/chain_fields.hpp"

namespace restitution::cli {
namespace {

// A field's value as its default shows in --help ("1", "auto", "[]").
std::string default_text(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) return v.empty() ? "[]" : v.dump();
  if (v.is_number_float()) return format_number(v.get<double>());
  return v.dump();
}

// One subcommand for any solver of the table: its options are the solver's fields (names,
// defaults, choices, groups and descriptions from the field list), and the point the library
// types and checks is the whole of the parse. The values are kept as CLI11 has them (text);
// the point gives the one-line error naming the field.
class SolverCommand : public Command {
 public:
  SolverCommand(CLI::App& parent, const Solver& solver) : solver_(solver) {
    app_ = parent.add_subcommand(solver.name, solver.description);
    app_->footer(solver.footer);
    for (const PointField& f : solver.fields) add(f);
    app_->add_flag("--json", json_, "Print one JSON object on stdout instead of the summary");
    app_->add_flag("--jsonl", jsonl_,
                   "Print the JSON object on one line (JSON Lines: one result per line)");
  }

  CLI::App* app() const override { return app_; }

  void check() const override {
    const Point point = parsed_point(solver_, *app_);
    if (solver_.output_required && !(json_ || jsonl_) && !point.options().given("out"))
      throw InputError("out", "give --out FILE.csv or --json");
    if (!(json_ || jsonl_)) return;
    for (const PointField& f : solver_.fields)
      if (f.writes_stdout && point.options().given(f.name))
        throw InputError(json_ ? "json" : "jsonl",
                         "conflicts with --" + f.name + " (which writes CSV)");
  }

  int run() override {
    check();
    return run_point_command(solver_, *app_, json_ || jsonl_, jsonl_);
  }

 private:
  const Solver& solver_;
  CLI::App* app_ = nullptr;
  bool json_ = false, jsonl_ = false;
  // Where CLI11 puts the values (never read: given_options() takes them from the results). A
  // deque keeps the references CLI11 holds as it grows.
  std::deque<std::string> texts_;
  std::deque<std::vector<std::string>> lists_;
  std::deque<bool> flags_;

  std::string help(const PointField& f) const { return solver_.help(f); }

  void add(const PointField& f) {
    const std::string name = "--" + f.name;
    CLI::Option* o = nullptr;
    if (f.name == "threads") {  // (also accepted before the subcommand: app.cpp)
      o = app_->add_option_function<int>(
                  name, [](const int& t) { set_max_threads(t); }, help(f))
              ->check(CLI::Range(0, 1024));
    } else if (f.type == FieldType::flag) {
      o = app_->add_flag(name, flags_.emplace_back(false), help(f));
      if (!f.group.empty()) o->group(f.group);
      return;
    } else if (f.type == FieldType::list) {
      o = app_->add_option(name, lists_.emplace_back(), help(f))->delimiter(',');
      if (!f.choices.empty()) o->check(CLI::IsMember(f.choices));
    } else {
      o = app_->add_option(name, texts_.emplace_back(), help(f));
      o->type_name(f.type == FieldType::number  ? "FLOAT"
                   : f.type == FieldType::count ? "UINT"
                                                : "TEXT");
      if (!f.choices.empty()) o->check(CLI::IsMember(f.choices));
      if (f.file) o->check(CLI::ExistingFile);
    }
    o->default_str(default_text(f.fallback));
    if (!f.group.empty()) o->group(f.group);
  }
};

}  // namespace

std::unique_ptr<Command> make_solver_command(CLI::App& parent, const Solver& solver) {
  return std::make_unique<SolverCommand>(parent, solver);
}

nlohmann::json given_options(const Solver& solver, const CLI::App& command) {
  nlohmann::json given = nlohmann::json::object();
  for (const CLI::Option* o : command.get_options()) {
    const std::string name = o->get_single_name();
    const PointField* f = solver.field(name);
    if (f == nullptr || o->count() == 0) continue;
    if (f->type == FieldType::flag) {
      given[name] = o->as<bool>();  // (--check-digits=false is false)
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
  auto scan_line = std::make_shared<std::unique_ptr<ProgressLine>>();
  ctx.scan_progress = [scan_line](const std::string& scan, double fraction,
                                  const std::string& text) {
    if (!*scan_line) *scan_line = std::make_unique<ProgressLine>(scan);
    (*scan_line)->update(fraction, text);
  };
  ctx.should_stop = [] { return interrupted(); };
  ctx.figure = [](const std::string& script, const std::vector<std::string>& args) {
    return run_script(script, args);
  };
  ctx.csv_comment = provenance_comment();
  ctx.stream = &std::cout;
  return ctx;
}

int run_point_command(const Solver& solver, const CLI::App& command, bool json, bool one_line) {
  const Point point = parsed_point(solver, command);
  RunContext ctx = cli_context();
  RunOutcome outcome;
  try {
    outcome = point.run(ctx);
  } catch (const InputError& e) {  // (a chain's springs or masses: the preset option made them)
    const std::string made_by = run::preset_field(point.options(), e.field());
    if (made_by.empty()) throw;
    throw InputError(made_by, e.message());
  }
  if (outcome.stop_reason == StopReason::interrupted && outcome.doc.is_null())
    return exit_code(StopReason::interrupted, outcome.what.c_str());
  if (json) {
    outcome.doc["provenance"] = provenance_json();
    outcome.doc["peak_memory_mb"] = peak_memory_mb();
    print_json(outcome.doc, one_line);
  } else {
    fmt::print("{}", outcome.summary);
  }
  if (outcome.figure_failed) return 1;
  return exit_code(outcome.stop_reason, outcome.what.c_str());
}

}  // namespace restitution::cli

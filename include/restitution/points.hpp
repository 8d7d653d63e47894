#pragma once
// State points and the solver table. A state point is one solver run's inputs, typed: every
// option of the solver (the CLI's long option without "--", a sweep spec's key, a Python
// keyword with '-' as '_'), checked against the solver's field list. The table (`solvers()`) is
// the one list of solvers: the CLI's subcommands, sweep specs, the Python module, checkpoints and
// `restitution schema` read it. Adding a solver is one entry here (src/run/solvers.cpp) plus its
// files.
//
// A point's identity (the SHA-256 that keys a sweep's store) is the canonical JSON of its
// physics fields (docs/conventions.md, "A state point's identity"): every field of the first
// store layout with its value, and a field added later only where it differs from its default,
// so adding an option with a default keeps every stored point's hash.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "restitution/observer.hpp"
#include "restitution/schema.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution {

enum class FieldType {
  number,  // a finite double (JSON number, or its text)
  count,   // a whole number >= 0 (JSON integer or an integral number, or its digits)
  text,    // a string; one of `choices` when they are given
  flag,    // a boolean
  list,    // words, each one of `choices` (a JSON array, or the CLI's comma-separated text)
};

// What a field's value means for a point.
enum class FieldRole {
  physics,  // part of the point's identity
  run,      // how one run is carried out or reported (records, files, checkpoints, threads):
            // not part of the identity, refused in a sweep (each point's result is its JSON)
};

struct PointField {
  std::string name;
  FieldType type = FieldType::number;
  nlohmann::json fallback;           // the default (null: none, e.g. no chain file)
  std::vector<std::string> choices;  // text: the accepted words (empty: any text)
  double lo = -std::numeric_limits<double>::infinity();  // number, count: the accepted range
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = true, hi_closed = true;
  FieldRole role = FieldRole::physics;
  std::string help;   // what it is (the CLI's --help line, the options reference)
  std::string group;  // the section it is listed in ("Chain", "Thermal initial state"; empty:
                      // the solver's own)
  bool file = false;  // text: the name of a file that must exist (a chain file, a checkpoint)
  // A run field whose output is CSV on stdout (a scan): a JSON result cannot go there too.
  bool writes_stdout = false;
  // In every identity since the first store layout (0.1.0). A field added later is false: it
  // enters a point's identity only when its value is not `fallback`, so points stored before it
  // existed keep their hashes. (Changing a field's fallback would change what those points
  // mean: the identity test pins both.)
  bool since_first = true;
};

// A point's options: every field of its solver with its value (the given one, else the
// default), and which were given (a check like "--k applies only to --preset homogeneous" asks).
class PointOptions {
 public:
  PointOptions() = default;
  PointOptions(nlohmann::json values, std::set<std::string> given)
      : values_(std::move(values)), given_(std::move(given)) {}

  double number(std::string_view name) const;
  std::uint64_t count(std::string_view name) const;
  std::size_t size(std::string_view name) const { return static_cast<std::size_t>(count(name)); }
  const std::string& text(std::string_view name) const;  // "" when null
  bool flag(std::string_view name) const;
  std::vector<std::string> list(std::string_view name) const;
  bool has(std::string_view name, std::string_view word) const;  // list(name) holds word
  bool given(std::string_view name) const { return given_.count(std::string(name)) > 0; }
  bool is_null(std::string_view name) const;
  const nlohmann::json& values() const { return values_; }
  const std::set<std::string>& given_names() const { return given_; }

 private:
  const nlohmann::json& at(std::string_view name) const;
  nlohmann::json values_ = nlohmann::json::object();
  std::set<std::string> given_;
};

// What a front end lends one run besides its point: how it shows progress and stops, and how it
// draws figures. Every member may be empty (a sweep's worker, Python without a callback).
struct RunContext {
  // An observer for one solver run ("hard wall", at v_c): the CLI's progress line, which stops
  // the run on SIGINT. Empty: none.
  std::function<std::unique_ptr<Observer>(const std::string& what, double velocity)> observer;
  // The spectrum solver's progress for a long spectrum.
  std::function<SpectrumProgress()> spectrum_progress;
  // A loop of runs (thermal samples): fraction done and a short text.
  std::function<void(double fraction, const std::string& text)> progress;
  // A scan's loop (src/run/scan.hpp): its name ("zeta scan"), fraction done and a short text.
  std::function<void(const std::string& scan, double fraction, const std::string& text)>
      scan_progress;
  // Polled between the runs of a loop: true stops it (an interrupted result).
  std::function<bool()> should_stop;
  // Draws a figure with one of the plotting scripts (scripts/<name>): false when it failed.
  std::function<bool(const std::string& script, const std::vector<std::string>& args)> figure;
  // The "# key: value" head of every CSV file the run writes (its provenance).
  std::string csv_comment;
  // Where a run writes rows as it goes when it has no file for them (a scan without out): the
  // CLI's stdout. Null: such a run needs its file (InputError naming out).
  std::ostream* stream = nullptr;
  // Notes on stderr (a large run's estimate, a resumed checkpoint's version): off in sweeps.
  bool notes = true;
};

// One finished run: the solver's JSON document (the CLI's --json object: the result's fields,
// `params`, `chain`, `units`, the solver's own keys and `timing`; not `provenance` nor
// `peak_memory_mb`, which the front end adds), the text summary the CLI prints without --json,
// and the stop reason its exit code follows.
struct RunOutcome {
  nlohmann::json doc;
  std::string summary;
  StopReason stop_reason = StopReason::receded;
  // What stopped when the result is not final, for the front end's warning ("the scan stopped
  // (interrupted)"): the run, or the loop it ran.
  std::string what = "the run";
  bool figure_failed = false;  // a figure the run was to draw could not be drawn (exit 1)
};

class Point;

struct Solver {
  std::string name;         // "hard"
  std::string summary;      // one line
  std::string description;  // what it computes, for `restitution <name> --help`
  std::string footer;       // examples, units and exit codes, after the options in --help
  OptionGroup docs = OptionGroup::hard;  // its options' descriptions (schema.hpp)
  bool sweeps = true;                    // a sweep spec may name it
  bool checkpoints = false;              // --checkpoint / --resume
  // Its result is a file or the JSON: the CLI wants --out or --json (no text summary alone).
  bool output_required = false;
  std::vector<PointField> fields;  // every option, physics and run
  // The options together: combinations the field list alone cannot judge, without reading
  // files or building chains. InputError naming the field.
  std::function<void(const PointOptions&)> check;
  // The run. InputError naming the field for what only the run can judge (a chain file's
  // content, a spectrum solver that does not apply). Throws Interrupted when ctx's observer
  // asks to stop before a result exists.
  std::function<RunOutcome(const PointOptions&, const RunContext&)> run;

  const PointField* field(std::string_view wanted) const;
  // A field's description: its own help, else the solver's option docs (schema.hpp), else the
  // chain's; std::logic_error when none has it (every field has one: a test asks).
  std::string help(const PointField& f) const;
};

// Every solver, in the order the CLI lists them.
std::span<const Solver> solvers();
// InputError("solver") naming the known ones when there is no such solver.
const Solver& solver(std::string_view name);

// A solver's point from the given options ({"n": 100, "engine": "modes", ...}; numbers also as
// their text, as a command line gives them). InputError naming the field (its name as given)
// for an unknown field, a value of the wrong type or out of its range, or a combination the
// solver's check refuses. Run fields are refused unless `allow_run_fields`.
class Point {
 public:
  Point(const Solver& solver, const nlohmann::json& given, bool allow_run_fields = false);

  const Solver& solver() const { return *solver_; }
  const PointOptions& options() const { return options_; }

  // {"solver", "options": the physics fields (see above), "chain_files": {key: SHA-256 of the
  // chain the file holds} when the point reads chain files}. Reads the chain files (InputError
  // naming the field when one is not a chain).
  nlohmann::json identity() const;
  // SHA-256 of identity()'s canonical JSON.
  std::string hash() const;

  RunOutcome run(const RunContext& ctx = {}) const { return solver_->run(options_, ctx); }

 private:
  const Solver* solver_;
  PointOptions options_;
};

}  // namespace restitution

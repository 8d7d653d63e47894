// `restitution sweep`: many state points of one solver into a SQLite store (sweep/store.hpp),
// on local threads, MPI ranks or Slurm array tasks; and `sweep status|export|summary|merge`.
#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "output.hpp"
#include "progress.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/threads.hpp"
#include "restitution/vocabulary.hpp"
#include "sweep/mpi.hpp"
#include "sweep/report.hpp"
#include "sweep/runner.hpp"

namespace restitution::cli {
namespace {

// A Slurm array task's index and the array's size from the environment (SLURM_ARRAY_TASK_ID,
// _MIN, _STEP, _COUNT); nullopt outside an array job.
std::optional<std::pair<std::size_t, std::size_t>> slurm_task() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (id == nullptr || count == nullptr) return std::nullopt;
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const char* step = std::getenv("SLURM_ARRAY_TASK_STEP");
  const long long i = std::atoll(id), lo = min ? std::atoll(min) : 0,
                  s = step ? std::atoll(step) : 1;
  const long long k = std::atoll(count);
  if (k < 1 || s < 1 || i < lo || (i - lo) % s != 0 || (i - lo) / s >= k)
    throw InputError("--task-index", fmt::format("cannot read the task from SLURM_ARRAY_TASK_ID={} "
                                                 "(min {}, step {}, count {}): give --task-index "
                                                 "and --task-count",
                                                 id, lo, s, k));
  return std::make_pair(static_cast<std::size_t>((i - lo) / s), static_cast<std::size_t>(k));
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> items;
  std::string item;
  for (char c : text + ",") {
    if (c != ',') {
      item += c;
    } else if (!item.empty()) {
      items.push_back(item);
      item.clear();
    }
  }
  return items;
}

// "I of K" from the store's meta.
std::pair<std::size_t, std::size_t> stored_task(const sweep::Store& store) {
  std::size_t i = 0, k = 1;
  if (const auto t = store.meta("task")) std::sscanf(t->c_str(), "%zu of %zu", &i, &k);
  return {i, std::max<std::size_t>(k, 1)};
}

class SweepCommand : public Command {
 public:
  explicit SweepCommand(CLI::App& parent) {
    app_ = parent.add_subcommand(
        "sweep",
        "Many runs of one solver, a state point each, into a SQLite store: the points of a spec\n"
        "(TOML, or JSON: the solver and its options, a list or an \"A:B\" range an axis). Each\n"
        "point is identified by the SHA-256 of its resolved options; rerunning resumes (done\n"
        "points are skipped). Runs on --workers threads, on every rank under mpirun, or on a\n"
        "Slurm array task's share (--task-index/--task-count, from SLURM_ARRAY_TASK_ID).");
    app_->footer(
        "Spec:\n"
        "  solver = \"hard\"        # hard | soft | md\n"
        "  combine = \"product\"    # or \"zip\"\n"
        "  [options]              # any long option of the solver, without the dashes\n"
        "  preset = \"random\"\n"
        "  n = [100, 1000]        # a list is an axis\n"
        "  seed = \"1:1000\"        # an inclusive integer range is an axis\n"
        "Examples:\n"
        "  restitution sweep disorder.toml --store disorder.sqlite --workers 2\n"
        "  mpirun -np 8 restitution sweep disorder.toml --store disorder.sqlite\n"
        "  restitution sweep summary disorder.sqlite --group-by n --key eta\n"
        "Exit codes: 0 every point done and final, 2 bad input (nothing ran) or an unusable\n"
        "store, 3 some points failed or stopped before their end was proved (sweep status\n"
        "lists them), 130 interrupted (rerun to resume).");
    app_->add_option("spec", spec_, "The spec file (TOML, or JSON: .json or a leading '{')");
    store_opt_ = app_->add_option("--store", store_, "The SQLite file (created if absent)");
    workers_opt_ =
        app_->add_option("--workers", workers_, "Solver threads (default: the cores not busy now)")
            ->check(CLI::Range(1u, 4096u))
            ->default_str("");  // (not 1: the cores not busy now)
    app_->add_flag("--retry-failed", retry_failed_, "Rerun the points stored as failed");
    index_opt_ = app_->add_option("--task-index", task_index_,
                                  "This task's share of the points: those whose hash modulo "
                                  "--task-count is I (default: from SLURM_ARRAY_TASK_ID)")
                     ->default_str("");
    count_opt_ = app_->add_option("--task-count", task_count_,
                                  "The number of tasks (default: SLURM_ARRAY_TASK_COUNT)")
                     ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20))
                     ->default_str("");
    app_->add_flag("--json", json_, "Print the sweep's counts as one JSON object");

    status_ = app_->add_subcommand("status", "Done, failed and pending points against the spec");
    status_->add_option("store", status_store_, "The SQLite file")->required();
    status_->add_option("--spec", status_spec_,
                        "Compare with this spec (default: the one last run into the store)");
    status_->add_flag("--json", json_, "One JSON object instead of the text");

    export_ = app_->add_subcommand("export", "Every row as CSV or JSON Lines");
    export_->add_option("store", export_store_, "The SQLite file")->required();
    export_->add_option("--format", format_, "csv (default) or jsonl")
        ->check(CLI::IsMember({"csv", "jsonl"}));
    export_->add_option("--keys", keys_,
                        "Result keys (a/b for nested ones; default csv: eta,collisions,"
                        "stop_reason; jsonl: the whole result)");
    export_->add_option("--output", output_,
                        "Write to this file (default: stdout); never over the store, an "
                        "existing file only with --force");
    export_->add_flag("--force", force_, "Replace an existing --output file");

    summary_ = app_->add_subcommand(
        "summary", "count, mean, std, standard error, min, max, 5/50/95 % quantiles per group");
    summary_->add_option("store", summary_store_, "The SQLite file")->required();
    summary_->add_option("--group-by", group_by_, "Options to group by, e.g. n,spread");
    summary_->add_option("--key", key_, "The result key (default eta)");
    summary_->add_option("--format", summary_format_, "text (default), csv or json")
        ->check(CLI::IsMember({"text", "csv", "json"}));

    merge_ = app_->add_subcommand("merge", "Merge task stores (Slurm array tasks) into one");
    merge_->add_option("out", merge_out_, "The merged SQLite file (created if absent)")->required();
    merge_->add_option("parts", merge_parts_, "The task stores")
        ->required()
        ->check(CLI::ExistingFile);
  }

  CLI::App* app() const override { return app_; }

  void check() const override {
    if (status_->parsed() || export_->parsed() || summary_->parsed() || merge_->parsed()) {
      if (!spec_.empty()) throw InputError("spec", "comes before --store, not with a subcommand");
      return;
    }
    if (spec_.empty()) throw InputError("spec", "missing: restitution sweep SPEC --store FILE");
    if (store_.empty()) throw InputError("--store", "missing: where the results go (a .sqlite)");
    if ((index_opt_->count() > 0) != (count_opt_->count() > 0))
      throw InputError(index_opt_->count() > 0 ? "--task-count" : "--task-index",
                       "--task-index and --task-count go together");
    if (index_opt_->count() > 0 && task_index_ >= task_count_)
      throw InputError("--task-index",
                       fmt::format("{} is not below --task-count {}", task_index_, task_count_));
  }

  int run() override {
    check();
    if (status_->parsed()) return run_status();
    if (export_->parsed()) return run_export();
    if (summary_->parsed()) return run_summary();
    if (merge_->parsed()) return run_merge();
    return run_sweep();
  }

 private:
  CLI::App *app_ = nullptr, *status_ = nullptr, *export_ = nullptr, *summary_ = nullptr,
           *merge_ = nullptr;
  CLI::Option *store_opt_ = nullptr, *workers_opt_ = nullptr, *index_opt_ = nullptr,
              *count_opt_ = nullptr;
  std::string spec_, store_;
  unsigned workers_ = 1;
  bool retry_failed_ = false, json_ = false, force_ = false;
  std::size_t task_index_ = 0, task_count_ = 1;
  std::string status_store_, status_spec_, export_store_, format_ = "csv", keys_, output_;
  std::string summary_store_, group_by_, key_ = "eta", summary_format_ = "text";
  std::string merge_out_;
  std::vector<std::string> merge_parts_;

  int run_sweep() {
    std::size_t index = task_index_, count = task_count_;
    if (index_opt_->count() == 0) {
      if (const auto t = slurm_task()) std::tie(index, count) = *t;
    }
    const unsigned workers =
        workers_opt_->count() > 0 ? workers_ : static_cast<unsigned>(free_cores());
    sweep::SweepHooks hooks;
    hooks.should_stop = [] { return interrupted(); };
    const Stopwatch clock;
    sweep::SweepCounts counts;
    int ranks = 1;
    if (sweep::mpi_world_size() > 1) {
      if (workers_opt_->count() > 0)
        throw InputError("--workers", "under mpirun every rank runs one solver: drop --workers");
      sweep::MpiSweepRequest request;
      // The plan runs while the other ranks wait (and while they start up, which free_cores()
      // would count as busy): on every core this rank may use.
      request.plan = [&] {
        return sweep::plan_sweep(sweep::read_spec(spec_), static_cast<unsigned>(allowed_cores()),
                                 index, count, [] { return interrupted(); });
      };
      request.store_path = store_;
      request.store_field = "--store";
      request.retry_failed = retry_failed_;
      request.hooks = hooks;
      const sweep::MpiSweepResult r = sweep::run_mpi(request);
      if (r.rank_error) return 2;
      if (r.rank != 0) return 0;
      counts = r.counts;
      ranks = r.size;
    } else {
      // An existing store is locked before the plan (a second sweep on it is refused at once);
      // a new one only after it (a spec refused by the plan leaves no file behind).
      std::unique_ptr<sweep::Store> store = sweep::open_run_store(store_, "--store", false);
      sweep::SweepPlan plan = sweep::plan_sweep(sweep::read_spec(spec_), workers, index, count,
                                                [] { return interrupted(); });
      if (!store) store = sweep::open_run_store(store_, "--store", true);
      sweep::record_sweep_meta(*store, plan);
      const std::vector<sweep::PlannedPoint> todo =
          sweep::pending_points(plan, *store, retry_failed_);
      counts =
          sweep::run_local(plan, todo, *store, workers, hooks, plan.points.size() - todo.size());
    }
    const double seconds = clock.seconds();
    const std::size_t ran = counts.done + counts.failed;
    const std::string where = ranks > 1
                                  ? fmt::format("{} MPI ranks", ranks)
                                  : fmt::format("{} worker{}", workers, workers == 1 ? "" : "s");
    if (json_) {
      print_json({{"store", store_},
                  {"points", counts.total},
                  {"already_stored", counts.skipped},
                  {"done", counts.done},
                  {"failed", counts.failed},
                  {"not_final", counts.not_final},
                  {"interrupted", counts.interrupted},
                  {"seconds", seconds},
                  {"points_per_s", seconds > 0 ? static_cast<double>(ran) / seconds : 0.0},
                  {"ranks", ranks},
                  {"workers", ranks > 1 ? ranks : static_cast<int>(workers)},
                  {"task_index", index},
                  {"task_count", count}},
                 false);
    } else {
      fmt::print(
          "sweep: {} points ({} already stored): {} done, {} failed in {:.2f} s "
          "({:.1f} points/s, {}) -> {}\n",
          counts.total, counts.skipped, counts.done, counts.failed, seconds,
          seconds > 0 ? static_cast<double>(ran) / seconds : 0.0, where, store_);
    }
    if (counts.stopped) {
      std::fprintf(stderr,
                   "sweep interrupted: the finished points are stored; rerun the same command "
                   "to resume\n");
      return 130;
    }
    // Like a single run that did not reach its proof: the store does not hold every answer.
    if (counts.failed > 0)
      std::fprintf(stderr, "warning: %zu points failed (restitution sweep status %s)\n",
                   counts.failed, files::shown(store_).c_str());
    if (counts.not_final > 0)
      std::fprintf(stderr,
                   "warning: %zu points stopped before their end was proved; their eta is not "
                   "final (restitution sweep status %s)\n",
                   counts.not_final, files::shown(store_).c_str());
    return counts.failed > 0 || counts.not_final > 0 ? 3 : 0;
  }

  int run_status() {
    const sweep::Store store(status_store_, true, "store");
    std::optional<sweep::Spec> spec;
    if (!status_spec_.empty()) {
      spec = sweep::read_spec(status_spec_);
    } else if (const auto text = store.meta("spec")) {
      spec = sweep::parse_spec(*text, true);
    }
    const auto [index, count] = stored_task(store);
    std::size_t done = 0, failed = 0, pending = 0, outside = 0, not_final = 0, points = 0;
    const auto statuses = store.statuses();
    std::unordered_map<std::string, bool> in_spec;
    if (spec) {
      const sweep::SweepPlan plan = sweep::plan_sweep(*spec, static_cast<unsigned>(free_cores()),
                                                      index, count, [] { return interrupted(); });
      points = plan.points.size();
      for (const sweep::PlannedPoint& p : plan.points) {
        in_spec[p.hash] = true;
        const auto it = statuses.find(p.hash);
        if (it == statuses.end()) ++pending;
      }
    }
    std::vector<std::pair<std::string, std::string>> failures;
    store.for_each([&](const sweep::Row& r) {
      if (spec && !in_spec.count(r.hash)) ++outside;
      if (r.status == "failed") {
        ++failed;
        if (failures.size() < 5) failures.emplace_back(r.hash, r.error);
        return;
      }
      ++done;
      const nlohmann::json result = sweep::stored_result(store, r);
      const auto reason = result.is_object() ? result.find("stop_reason") : result.end();
      if (!result.is_object() ||
          (reason != result.end() &&
           !(reason->is_string() &&
             is_final(from_string<StopReason>(reason->get<std::string>(), "stop_reason")))))
        ++not_final;
    });
    if (json_) {
      nlohmann::json f = nlohmann::json::array();
      for (const auto& [hash, error] : failures) f.push_back({{"hash", hash}, {"error", error}});
      print_json({{"store", status_store_},
                  {"spec_points", spec ? nlohmann::json(points) : nlohmann::json()},
                  {"done", done},
                  {"failed", failed},
                  {"pending", spec ? nlohmann::json(pending) : nlohmann::json()},
                  {"not_in_spec", outside},
                  {"not_final", not_final},
                  {"task_index", index},
                  {"task_count", count},
                  {"failures", f}},
                 false);
      return 0;
    }
    fmt::print("{}: {} rows", status_store_, done + failed);
    if (spec)
      fmt::print(" against a spec of {} points ({}, task {} of {})", points, spec->solver, index,
                 count);
    fmt::print("\n  done     {}{}\n  failed   {}\n", done,
               not_final > 0
                   ? fmt::format(" ({} not final: stopped before the end was proved)", not_final)
                   : "",
               failed);
    if (spec) fmt::print("  pending  {}\n", pending);
    if (outside > 0) fmt::print("  not in the spec  {}\n", outside);
    for (const auto& [hash, error] : failures)
      fmt::print("  failed {}: {}\n", hash.substr(0, 12), error);
    return 0;
  }

  int run_export() {
    // (The store is noted as an input when opened: --output can never name it.)
    const sweep::Store store(export_store_, true, "store");
    std::vector<std::string> keys = split(keys_);
    if (keys.empty() && format_ == "csv") keys = {"eta", "collisions", "stop_reason"};
    const auto write = [&](std::ostream& out) {
      if (format_ == "csv") {
        sweep::export_csv(store, keys, out);
      } else {
        sweep::export_jsonl(store, keys, out);
      }
    };
    if (!output_.empty()) {
      files::AtomicFile file(
          output_, {"--output", format_ == "csv" ? "CSV export" : "JSONL export", force_, nullptr});
      write(file.out());
      file.commit();  // every write checked: a full disk is one line, the old file kept
      return 0;
    }
    write(std::cout);
    std::cout.flush();
    if (!std::cout) {
      std::cout.clear();
      throw files::OutputError("stdout", "cannot write the export");
    }
    files::flush_stdout();
    return 0;
  }

  int run_summary() {
    const sweep::Store store(summary_store_, true, "store");
    const std::vector<std::string> group_by = split(group_by_);
    const std::vector<sweep::GroupSummary> groups = sweep::summarize_store(store, group_by, key_);
    const auto number = [](double v) { return fmt::format("{:.9g}", v); };
    if (summary_format_ == "json") {
      nlohmann::json out = nlohmann::json::array();
      for (const sweep::GroupSummary& g : groups) {
        nlohmann::json group = nlohmann::json::object();
        for (std::size_t i = 0; i < group_by.size(); ++i) group[group_by[i]] = g.group[i];
        const Summary& s = g.stats;
        out.push_back({{"group", group},
                       {"key", key_},
                       {"count", s.count},
                       {"mean", s.mean},
                       {"std", s.std},
                       {"sem", s.sem},
                       {"min", s.min},
                       {"max", s.max},
                       {"q05", s.q05},
                       {"q50", s.q50},
                       {"q95", s.q95}});
      }
      print_json(out, false);
      return 0;
    }
    const bool csv = summary_format_ == "csv";
    const std::vector<std::string> stats{"count", "mean", "std", "sem", "min",
                                         "max",   "q05",  "q50", "q95"};
    std::vector<std::vector<std::string>> table;
    std::vector<std::string> header = group_by;
    header.insert(header.end(), stats.begin(), stats.end());
    table.push_back(header);
    for (const sweep::GroupSummary& g : groups) {
      std::vector<std::string> row;
      for (const nlohmann::json& v : g.group)
        row.push_back(v.is_string() ? v.get<std::string>() : v.dump());
      const Summary& s = g.stats;
      row.push_back(std::to_string(s.count));
      for (double v : {s.mean, s.std, s.sem, s.min, s.max, s.q05, s.q50, s.q95})
        row.push_back(number(v));
      table.push_back(row);
    }
    std::vector<std::size_t> width(header.size(), 0);
    for (const auto& row : table)
      for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
    if (!csv)
      fmt::print("{} per group ({} done rows)\n", key_, [&] {
        std::size_t n = 0;
        for (const auto& g : groups) n += g.stats.count;
        return n;
      }());
    for (const auto& row : table) {
      std::string line;
      for (std::size_t i = 0; i < row.size(); ++i) {
        if (csv) {
          line += (i ? "," : "") + row[i];
        } else {
          line += fmt::format("{:>{}}  ", row[i], width[i]);
        }
      }
      line.erase(line.find_last_not_of(' ') + 1);
      fmt::print("{}\n", line);
    }
    return 0;
  }

  int run_merge() {
    // Every part a store file (a FIFO or a device refused before SQLite opens it), none the
    // output itself (by any name): merging a store into itself would wait on its own lock.
    for (const std::string& part : merge_parts_) {
      files::require_regular(part, "parts", true);
      if (files::same_file(part, merge_out_))
        throw InputError("parts", files::shown(part) + " is the merged store itself (" +
                                      files::shown(merge_out_) + ")");
    }
    sweep::Store out(merge_out_, false, "out");
    out.lock();
    std::optional<std::string> spec;
    bool same_spec = true;
    std::size_t added = 0;
    for (const std::string& part : merge_parts_) {
      added += out.merge_from(part);
      const sweep::Store p(part, true, "parts");
      const auto s = p.meta("spec");
      if (!spec) {
        spec = s;
      } else if (s != spec) {
        same_spec = false;
      }
    }
    if (spec && same_spec) {
      out.set_meta("spec", *spec);
      for (const sweep::Store p(merge_parts_.front(), true, "parts");
           const char* key : {"solver", "version", "provenance"}) {
        if (const auto v = p.meta(key)) out.set_meta(key, *v);
      }
    } else if (!same_spec) {
      std::fprintf(stderr,
                   "warning: the parts were run with different specs; the merged store "
                   "records none (sweep status --spec SPEC compares with one)\n");
    }
    out.set_meta("task", "0 of 1");
    fmt::print(
        "merged {} stores into {}: {} rows new or replacing failures; {} rows ({} done, "
        "{} failed)\n",
        merge_parts_.size(), merge_out_, added, out.count(), out.count("done"),
        out.count("failed"));
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> make_sweep_command(CLI::App& parent) {
  return std::make_unique<SweepCommand>(parent);
}

}  // namespace restitution::cli

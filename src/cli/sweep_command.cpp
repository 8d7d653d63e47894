// `restitution sweep`: many state points of one solver into a SQLite store (sweep/store.hpp),
// on local threads, MPI ranks or Slurm array tasks; its subcommands are sweep_<name>.cpp.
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
#include "sweep_subcommands.hpp"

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
    std::string names;  // (the solver table's sweep solvers)
    for (const std::string& n : sweep::sweep_solvers()) names += (names.empty() ? "" : " | ") + n;
    app_->footer(
        "Spec:\n"
        "  solver = \"hard\"        # " +
        names +
        "\n"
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
    if (status_->parsed()) return sweep_status(status_store_, status_spec_, json_);
    if (export_->parsed()) return sweep_export(export_store_, format_, keys_, output_, force_);
    if (summary_->parsed()) return sweep_summary(summary_store_, group_by_, key_, summary_format_);
    if (merge_->parsed()) return sweep_merge(merge_out_, merge_parts_);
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
};

}  // namespace

std::unique_ptr<Command> make_sweep_command(CLI::App& parent) {
  return std::make_unique<SweepCommand>(parent);
}

}  // namespace restitution::cli

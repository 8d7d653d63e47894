#pragma once
// Running a sweep: the plan (every point resolved, hashed and costed), the points still to do
// against a store, and the local runner (one solver per worker thread, the store written by the
// calling thread in batches). sweep_mpi.cpp runs the same plan over MPI ranks.
#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "run/chain_fields.hpp"
#include "run/progress_line.hpp"
#include "sweep/point.hpp"
#include "sweep/spec.hpp"
#include "sweep/store.hpp"

namespace restitution::sweep {

struct PlannedPoint {
  std::size_t index = 0;  // in the spec (Spec::point)
  std::string hash;       // SHA-256 of the state point's canonical JSON
  double cost = 0;        // the order of the work: n^2 (the hard wall's impact-mode steps)
};

struct SweepPlan {
  Spec spec;
  std::vector<PlannedPoint> points;  // distinct state points of this task, in spec order
  std::size_t repeated = 0;          // points of the spec that were the same state point
  std::size_t task_index = 0, task_count = 1;
};

// Resolves every point (on at most `threads` threads, never more than points): InputError
// naming the key of the first point the solver refuses, before anything runs. With task_count
// K > 1, keeps the points whose hash falls to task_index (the hash's first 64 bits modulo K): a
// Slurm array task's share. should_stop (the front end's: a SIGINT, Ctrl-C in Python) is polled
// on the calling thread between points; true throws Interrupted within a few points.
SweepPlan plan_sweep(Spec spec, unsigned threads, std::size_t task_index = 0,
                     std::size_t task_count = 1, const std::function<bool()>& should_stop = {});

// The store a sweep writes, locked (Store::lock: a second sweep on it is refused) for as long as
// it is open. With create false, nullptr when the file does not exist yet.
std::unique_ptr<Store> open_run_store(const std::string& path, const std::string& field,
                                      bool create);

// The plan's points the store has no done row for (and no failed one, unless retry_failed),
// largest first (ties in spec order): the long points start early, the short ones fill the end.
std::vector<PlannedPoint> pending_points(const SweepPlan& plan, const Store& store,
                                         bool retry_failed);

// The spec, the task and the build, recorded in the store's meta table.
void record_sweep_meta(Store& store, const SweepPlan& plan);

// Runs spec point `index` on this thread and times it: its row for the store (done or failed),
// or nullopt when a signal stopped it (it stays pending). The row's hash is the plan's, checked
// against the point as run; with planned_hash empty (a worker rank) it is derived.
std::optional<Row> run_point(const Spec& spec, std::size_t index, const std::string& planned_hash,
                             const std::function<bool()>& should_stop = {});

struct SweepCounts {
  std::size_t total = 0;    // this task's distinct points
  std::size_t skipped = 0;  // already in the store
  std::size_t done = 0, failed = 0;
  std::size_t not_final = 0;    // done, but its stop_reason is not final (the end not proved)
  std::size_t interrupted = 0;  // stopped by a signal: not stored, still pending
  double seconds = 0;
  bool stopped = false;  // a signal or should_stop ended it early
};

// What a sweep's calling thread is told and asked while it runs.
struct SweepHooks {
  bool progress_line = true;          // on stderr, when it is a terminal
  std::function<bool()> should_stop;  // polled; true: finish the running points, stop
  std::function<void(const SweepCounts&)> on_progress;  // after each commit
};

// The store's side of a running sweep: finished rows from any thread, a commit at most every
// half second (so a kill -9 loses at most the last half second of points) and at the end, the
// progress line (points done of total, rate, time left, failures).
class Collector {
 public:
  Collector(Store& store, SweepCounts counts, const SweepHooks& hooks);
  void add(Row row);              // any thread
  void interrupted_point();       // any thread: a point a signal stopped
  void poll(bool force = false);  // the store's thread: commit when due
  SweepCounts counts() const;
  double mean_seconds() const;  // per finished point so far (0: none yet)

 private:
  Store& store_;
  const SweepHooks& hooks_;
  mutable std::mutex mutex_;
  std::vector<Row> rows_;
  SweepCounts counts_;
  double point_seconds_ = 0;
  std::size_t finished_ = 0;
  run::Stopwatch clock_;
  double last_commit_ = 0;
  run::ProgressLine line_{"sweep"};
};

// Whether a stored result is an answer: its stop_reason is final (an unreadable one is not).
bool is_final_result(const std::string& result);

// Runs `todo` on `workers` threads and stores every finished point. Every thread is joined on
// every path: an error (a failed commit, a worker's exception) stops the workers and is thrown
// once they have finished.
SweepCounts run_local(const SweepPlan& plan, const std::vector<PlannedPoint>& todo, Store& store,
                      unsigned workers, const SweepHooks& hooks, std::size_t skipped);

}  // namespace restitution::sweep

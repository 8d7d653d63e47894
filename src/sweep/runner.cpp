#include "runner.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <functional>
#include <system_error>
#include <thread>
#include <unordered_map>

#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/version.hpp"
#include "restitution/vocabulary.hpp"
#include "run/canonical.hpp"
#include "run/provenance.hpp"

namespace restitution::sweep {
namespace {

// The hash's first 64 bits.
std::uint64_t hash_prefix(const std::string& hash) {
  return std::stoull(hash.substr(0, 16), nullptr, 16);
}

double point_cost(const nlohmann::json& state) {
  const nlohmann::json& options = state["options"];
  const double n =
      options.contains("n") && options["n"].is_number() ? options["n"].get<double>() : 0.0;
  return n * n;
}

// Threads joined on every path: the destructor sets `stop` and joins, so neither an exception
// on the owning thread nor a thread that could not start leaves a joinable std::thread behind
// (std::terminate).
class WorkerPool {
 public:
  explicit WorkerPool(std::atomic<bool>& stop) : stop_(stop) {}
  ~WorkerPool() {
    stop_ = true;
    for (std::thread& t : threads_) t.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  // False when the system refuses another thread (the work goes on with the others).
  template <class Work>
  bool start(Work& work) {
    try {
      threads_.emplace_back(std::ref(work));
      return true;
    } catch (const std::system_error&) {
      return false;
    }
  }
  std::size_t size() const { return threads_.size(); }

 private:
  std::atomic<bool>& stop_;
  std::vector<std::thread> threads_;
};

// ISO 8601, UTC, milliseconds.
std::string utc_now_ms() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()) % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[40];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &utc);
  return fmt::format("{}.{:03d}Z", buffer, static_cast<int>(ms.count()));
}

}  // namespace

SweepPlan plan_sweep(Spec spec, unsigned threads, std::size_t task_index, std::size_t task_count,
                     const std::function<bool()>& should_stop) {
  const std::vector<std::string> sweeping = sweep_solvers();
  if (std::find(sweeping.begin(), sweeping.end(), spec.solver) == sweeping.end()) {
    resolve_point(spec.solver, nlohmann::json::object());  // the one line naming the solver
  }
  const std::size_t size = spec.size();
  std::vector<PlannedPoint> all(size);
  std::vector<std::exception_ptr> errors(size);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false}, stop{false};
  bool asked_to_stop = false;
  const auto plan_one = [&](std::size_t i) {
    try {
      const nlohmann::json state = resolve_point(spec.solver, spec.point(i));
      all[i] = {i, sha256_hex(canonical_json(state)), point_cost(state)};
    } catch (...) {
      errors[i] = std::current_exception();
      failed = true;
    }
  };
  const auto work = [&] {
    for (std::size_t i; !failed && !stop && (i = next.fetch_add(1)) < size;) plan_one(i);
  };
  {
    WorkerPool pool(stop);
    const std::size_t most = std::max<std::size_t>(1, std::min<std::size_t>(threads, size));
    for (std::size_t t = 1; t < most; ++t) pool.start(work);
    // This thread plans too, and asks should_stop between points: only here, since Python
    // sees signals on its main thread only.
    const std::function<bool()> stopping =
        should_stop ? should_stop : std::function<bool()>([] { return false; });
    for (std::size_t i, done = 0; !failed && (i = next.fetch_add(1)) < size; ++done) {
      if (done % 16 == 0 && stopping()) {
        asked_to_stop = true;
        stop = true;
        break;
      }
      plan_one(i);
    }
    if (!failed && !asked_to_stop && stopping()) asked_to_stop = true;
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);  // the first point in spec order that failed
  }
  if (asked_to_stop) throw Interrupted("sweep planning");
  SweepPlan plan;
  plan.spec = std::move(spec);
  plan.task_index = task_index;
  plan.task_count = task_count;
  std::unordered_map<std::string, bool> seen;
  for (PlannedPoint& p : all) {
    if (!seen.emplace(p.hash, true).second) {
      ++plan.repeated;
      continue;
    }
    if (task_count > 1 && hash_prefix(p.hash) % task_count != task_index) continue;
    plan.points.push_back(std::move(p));
  }
  return plan;
}

std::unique_ptr<Store> open_run_store(const std::string& path, const std::string& field,
                                      bool create) {
  std::error_code ec;
  if (!create && !std::filesystem::exists(std::filesystem::symlink_status(path, ec)))
    return nullptr;
  auto store = std::make_unique<Store>(path, false, field);
  store->lock();
  return store;
}

std::vector<PlannedPoint> pending_points(const SweepPlan& plan, const Store& store,
                                         bool retry_failed) {
  const auto status = store.statuses();
  std::vector<PlannedPoint> todo;
  for (const PlannedPoint& p : plan.points) {
    const auto it = status.find(p.hash);
    if (it == status.end() || (retry_failed && it->second == "failed")) todo.push_back(p);
  }
  std::stable_sort(todo.begin(), todo.end(),
                   [](const PlannedPoint& a, const PlannedPoint& b) { return a.cost > b.cost; });
  return todo;
}

void record_sweep_meta(Store& store, const SweepPlan& plan) {
  store.set_meta("spec", canonical_json(plan.spec.as_given));
  store.set_meta("solver", plan.spec.solver);
  store.set_meta("task", fmt::format("{} of {}", plan.task_index, plan.task_count));
  store.set_meta("version", run::version_text());
  store.set_meta("provenance", run::provenance_json().dump());
}

std::optional<Row> run_point(const Spec& spec, std::size_t index, const std::string& planned_hash,
                             const std::function<bool()>& should_stop) {
  static const std::string host = run::host_name(), build = run::version_text();
  Row row;
  row.started = utc_now_ms();
  const run::Stopwatch clock;
  const PointOutcome outcome = solve_point(spec.solver, spec.point(index), should_stop);
  if (outcome.status == PointOutcome::Status::interrupted) return std::nullopt;
  row.seconds = clock.seconds();
  row.finished = utc_now_ms();
  row.params = canonical_json(outcome.state);
  row.hash = planned_hash;
  if (!outcome.state.is_null()) {
    const std::string hash = sha256_hex(row.params);
    // (The only input that can change between the plan and the run is a chain file.)
    if (!planned_hash.empty() && hash != planned_hash)
      throw InputError("spec", "point " + std::to_string(index) +
                                   " is another state point now than when planned: a chain file "
                                   "it names changed during the sweep; rerun it");
    row.hash = hash;
  }
  row.status = outcome.status == PointOutcome::Status::done ? "done" : "failed";
  if (outcome.status == PointOutcome::Status::done) row.result = outcome.result.dump();
  row.error = outcome.error;
  row.host = host;
  row.version = build;
  row.timing = outcome.timing.is_null() ? "{}" : outcome.timing.dump();
  return row;
}

Collector::Collector(Store& store, SweepCounts counts, const SweepHooks& hooks)
    : store_(store), hooks_(hooks), counts_(counts) {
  if (!hooks.progress_line) line_.disable();
}

bool is_final_result(const std::string& result) {
  try {
    const nlohmann::json doc = files::parse_json(result, "result");
    if (!doc.is_object()) return false;
    const auto it = doc.find("stop_reason");
    if (it == doc.end()) return true;  // (a solver whose every answer is final)
    return it->is_string() && is_final(from_string<StopReason>(it->get<std::string>(), "result"));
  } catch (const InputError&) {
    return false;
  }
}

void Collector::add(Row row) {
  const bool not_final = row.status == "done" && !is_final_result(row.result);
  const std::lock_guard<std::mutex> lock(mutex_);
  (row.status == "done" ? counts_.done : counts_.failed) += 1;
  counts_.not_final += not_final ? 1 : 0;
  point_seconds_ += row.seconds;
  ++finished_;
  rows_.push_back(std::move(row));
}

void Collector::interrupted_point() {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++counts_.interrupted;
}

SweepCounts Collector::counts() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  SweepCounts c = counts_;
  c.seconds = clock_.seconds();
  return c;
}

double Collector::mean_seconds() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return finished_ > 0 ? point_seconds_ / static_cast<double>(finished_) : 0.0;
}

void Collector::poll(bool force) {
  const double now = clock_.seconds();
  if (!force && now - last_commit_ < 0.5) return;
  std::vector<Row> batch;
  SweepCounts c;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    batch.swap(rows_);
    c = counts_;
  }
  store_.insert(batch);  // one transaction
  last_commit_ = now;
  c.seconds = now;
  const std::size_t finished = c.done + c.failed, todo = c.total - c.skipped;
  const double rate = now > 0 ? static_cast<double>(finished) / now : 0.0;
  line_.update(todo > 0 ? static_cast<double>(finished) / static_cast<double>(todo) : 1.0,
               fmt::format("{} of {} points, {:.1f}/s, {} failed", c.skipped + finished, c.total,
                           rate, c.failed));
  if (hooks_.on_progress) hooks_.on_progress(c);
}

SweepCounts run_local(const SweepPlan& plan, const std::vector<PlannedPoint>& todo, Store& store,
                      unsigned workers, const SweepHooks& hooks, std::size_t skipped) {
  SweepCounts start;
  start.total = plan.points.size();
  start.skipped = skipped;
  Collector collector(store, start, hooks);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  const unsigned count = static_cast<unsigned>(
      std::min<std::size_t>(std::max(1u, workers), std::max<std::size_t>(1, todo.size())));
  std::atomic<unsigned> running{0};
  // (The workers see the calling thread's decision: should_stop is asked on that thread only.)
  const std::function<bool()> worker_stop = [&stop] { return stop.load(); };
  const auto work = [&] {
    struct Leave {
      std::atomic<unsigned>& running;
      ~Leave() { --running; }
    } leave{running};
    try {
      for (std::size_t i; !stop && (i = next.fetch_add(1)) < todo.size();) {
        if (auto row = run_point(plan.spec, todo[i].index, todo[i].hash, worker_stop)) {
          collector.add(std::move(*row));
        } else {
          collector.interrupted_point();
        }
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  bool stopped = false;
  {
    WorkerPool pool(stop);
    for (unsigned t = 0; t < count; ++t) {
      ++running;
      if (!pool.start(work)) {
        --running;
        break;
      }
    }
    if (pool.size() == 0)
      throw std::runtime_error("cannot start a worker thread (the system has no more threads)");
    while (running.load() > 0) {  // this thread owns the store
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!stopped && hooks.should_stop && hooks.should_stop()) {
        stopped = true;
        stop = true;
      }
      try {
        collector.poll();
      } catch (...) {  // (a failed commit: the workers stop, and are joined before it is thrown)
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  }
  try {
    collector.poll(true);  // what finished, also when a worker failed
  } catch (...) {
    if (!error) throw;
  }
  if (error) std::rethrow_exception(error);
  SweepCounts counts = collector.counts();
  counts.stopped = stopped || counts.interrupted > 0;
  return counts;
}

}  // namespace restitution::sweep

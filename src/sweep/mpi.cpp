#include "mpi.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <thread>
#include <unordered_map>

#include "restitution/errors.hpp"
#include "restitution/files.hpp"

#if RESTITUTION_HAVE_MPI
#include <mpi.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#endif

namespace restitution::sweep {

int mpi_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    if (const char* v = std::getenv(name)) {
      const int size = std::atoi(v);
      if (size > 0) return size;
    }
  }
  return 1;
}

#if !RESTITUTION_HAVE_MPI

bool have_mpi() {
  return false;
}

MpiSweepResult run_mpi(const MpiSweepRequest&) {
  throw InputError("sweep",
                   "this build has no MPI (install libopenmpi-dev and rebuild); under mpirun "
                   "every rank would write the store");
}

#else

bool have_mpi() {
  return true;
}

namespace {

constexpr int tag_results = 1;  // worker -> rank 0: the rows of its last chunk (JSON), a request
constexpr int tag_work = 2;  // rank 0 -> worker: the spec indices of its next chunk (empty: stop)
constexpr int tag_spec = 3;

struct MpiScope {
  MpiScope() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // MPI on this thread only
  }
  ~MpiScope() { MPI_Finalize(); }
  MpiScope(const MpiScope&) = delete;
  MpiScope& operator=(const MpiScope&) = delete;
};

nlohmann::json row_json(const Row& r) {
  return {{"hash", r.hash},         {"params", r.params},   {"result", r.result},
          {"status", r.status},     {"error", r.error},     {"started", r.started},
          {"finished", r.finished}, {"seconds", r.seconds}, {"host", r.host},
          {"version", r.version},   {"timing", r.timing}};
}

// (A message from another rank, checked as any JSON read: at() and get<> throw on a wrong
// shape, which the loop below turns into an error rather than a crash.)
Row json_row(const nlohmann::json& j) {
  Row r;
  r.hash = j.at("hash");
  r.params = j.at("params");
  r.result = j.at("result");
  r.status = j.at("status");
  r.error = j.at("error");
  r.started = j.at("started");
  r.finished = j.at("finished");
  r.seconds = j.at("seconds");
  r.host = j.at("host");
  r.version = j.at("version");
  r.timing = j.at("timing");
  return r;
}

void send_text(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive_text(int from, int tag, int* source = nullptr) {
  MPI_Status status;
  MPI_Probe(from, tag, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (source != nullptr) *source = status.MPI_SOURCE;
  return text;
}

// Hands out the pending points in order, to rank 0's thread and to the other ranks.
class Dispatcher {
 public:
  explicit Dispatcher(const std::vector<PlannedPoint>& todo) : todo_(todo) {}
  std::vector<std::size_t> take(std::size_t most) {  // positions in todo
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::size_t> chunk;
    while (!stopped_ && next_ < todo_.size() && chunk.size() < most) chunk.push_back(next_++);
    return chunk;
  }
  std::size_t remaining() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return stopped_ ? 0 : todo_.size() - next_;
  }
  void stop() {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
  }

 private:
  const std::vector<PlannedPoint>& todo_;
  mutable std::mutex mutex_;
  std::size_t next_ = 0;
  bool stopped_ = false;
};

// Rank 0's word that the plan is made (1) or refused (0), matching the workers' MPI_Ibcast.
void broadcast_ok(int ok) {
  MPI_Request request;
  MPI_Ibcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD, &request);
  MPI_Wait(&request, MPI_STATUS_IGNORE);
}

// A worker rank: the spec from rank 0, then chunks until an empty one.
void serve_as_worker(const Spec& spec, const std::function<bool()>& should_stop) {
  nlohmann::json rows = nlohmann::json::array();
  for (;;) {
    send_text(rows.dump(), 0, tag_results);
    rows = nlohmann::json::array();
    MPI_Status status;
    MPI_Probe(0, tag_work, MPI_COMM_WORLD, &status);
    int count = 0;
    MPI_Get_count(&status, MPI_UINT64_T, &count);
    std::vector<std::uint64_t> chunk(static_cast<std::size_t>(count));
    MPI_Recv(chunk.data(), count, MPI_UINT64_T, 0, tag_work, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (chunk.empty()) return;
    for (const std::uint64_t index : chunk) {
      const std::optional<Row> done = run_point(spec, index, "", should_stop);
      if (!done) {
        rows.push_back({{"interrupted", index}});
        continue;
      }
      nlohmann::json row = row_json(*done);
      row["index"] = index;
      rows.push_back(std::move(row));
    }
  }
}

}  // namespace

MpiSweepResult run_mpi(const MpiSweepRequest& request) {
  // A rank whose launcher (mpirun, or orted on another node) dies, killed with -9 say, would run
  // on alone: let its death be a SIGTERM here, which stops the sweep as Ctrl-C does (rank 0
  // stores what finished).
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() == 1) std::raise(SIGTERM);  // (it died before the line above)
  const MpiScope mpi;
  MpiSweepResult out;
  MPI_Comm_rank(MPI_COMM_WORLD, &out.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &out.size);
  if (out.rank != 0) {
    // Wait for rank 0's plan without spinning (a blocking broadcast would poll a core that the
    // plan's threads need).
    int ok = 0, done = 0;
    MPI_Request request_ok;
    MPI_Ibcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD, &request_ok);
    while (MPI_Test(&request_ok, &done, MPI_STATUS_IGNORE) == MPI_SUCCESS && done == 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (ok == 0) {
      out.rank_error = true;
      return out;
    }
    serve_as_worker(spec_from_json(files::parse_json(receive_text(0, tag_spec), "MPI message")),
                    request.hooks.should_stop);
    return out;
  }

  // Rank 0: the plan and the store, or the error every rank exits on.
  SweepPlan plan;
  std::unique_ptr<Store> store;
  std::vector<PlannedPoint> todo;
  try {
    // Locked before the plan when the store exists (a second sweep is refused at once), else
    // after it (a refused spec leaves no file).
    store = open_run_store(request.store_path, request.store_field, false);
    plan = request.plan();
    if (!store) store = open_run_store(request.store_path, request.store_field, true);
    record_sweep_meta(*store, plan);
    todo = pending_points(plan, *store, request.retry_failed);
  } catch (...) {
    broadcast_ok(0);
    throw;
  }
  broadcast_ok(1);
  const std::string spec_text = plan.spec.as_given.dump();
  for (int r = 1; r < out.size; ++r) send_text(spec_text, r, tag_spec);

  std::unordered_map<std::size_t, const PlannedPoint*> by_index;
  for (const PlannedPoint& p : todo) by_index.emplace(p.index, &p);
  SweepCounts start;
  start.total = plan.points.size();
  start.skipped = plan.points.size() - todo.size();
  Collector collector(*store, start, request.hooks);
  Dispatcher dispatcher(todo);

  // Rank 0's own worker thread.
  std::atomic<bool> local_running{true};
  std::exception_ptr local_error;
  std::thread local([&] {
    try {
      for (;;) {
        const std::vector<std::size_t> one = dispatcher.take(1);
        if (one.empty()) break;
        const PlannedPoint& p = todo[one.front()];
        if (auto row = run_point(plan.spec, p.index, p.hash, request.hooks.should_stop)) {
          collector.add(std::move(*row));
        } else {
          collector.interrupted_point();
        }
      }
    } catch (...) {
      local_error = std::current_exception();
      dispatcher.stop();
    }
    local_running = false;
  });

  int workers = out.size - 1;
  bool stopped = false;
  std::exception_ptr error;
  while (workers > 0 || local_running) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, tag_results, MPI_COMM_WORLD, &flag, &status);
    if (flag != 0) {
      int source = 0;
      const std::string text = receive_text(status.MPI_SOURCE, tag_results, &source);
      try {
        for (const nlohmann::json& j : files::parse_json(text, "MPI message")) {
          if (j.contains("interrupted")) {
            collector.interrupted_point();
            continue;
          }
          Row row = json_row(j);
          const auto it = by_index.find(j.at("index").get<std::size_t>());
          if (it == by_index.end() || (!row.hash.empty() && row.hash != it->second->hash))
            throw InputError("spec", "rank " + std::to_string(source) +
                                         " ran another state point than the one it was handed: a "
                                         "chain file it names changed during the sweep; rerun it");
          row.hash = it->second->hash;
          collector.add(std::move(row));
        }
      } catch (...) {
        if (!error) error = std::current_exception();
        dispatcher.stop();
      }
      // The next chunk: ~50 ms of work at the pace so far, never more than a fair share.
      const double mean = collector.mean_seconds();
      std::size_t most = mean > 0 ? static_cast<std::size_t>(0.05 / mean) : 1;
      const std::size_t share =
          dispatcher.remaining() / (2 * static_cast<std::size_t>(out.size)) + 1;
      most = std::clamp<std::size_t>(most, 1, std::min<std::size_t>(share, 256));
      std::vector<std::uint64_t> chunk;
      for (const std::size_t position : dispatcher.take(most))
        chunk.push_back(todo[position].index);
      MPI_Send(chunk.data(), static_cast<int>(chunk.size()), MPI_UINT64_T, source, tag_work,
               MPI_COMM_WORLD);
      if (chunk.empty()) --workers;
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(1000));
    }
    if (!stopped && request.hooks.should_stop && request.hooks.should_stop()) {
      stopped = true;
      dispatcher.stop();
    }
    try {
      collector.poll();
    } catch (...) {  // (the ranks are still told to stop: a throw here would leave them waiting)
      if (!error) error = std::current_exception();
      dispatcher.stop();
    }
  }
  local.join();
  collector.poll(true);
  if (local_error) std::rethrow_exception(local_error);
  if (error) std::rethrow_exception(error);
  out.counts = collector.counts();
  out.counts.stopped = stopped || out.counts.interrupted > 0;
  return out;
}

#endif

}  // namespace restitution::sweep

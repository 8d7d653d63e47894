#include "restitution/threads.hpp"

#include <dirent.h>
#include <omp.h>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "engine/threads.hpp"

namespace restitution {
namespace {

thread_local int requested_threads = 0;  // set_max_threads; 0: the OpenMP default
std::atomic<int> most_used{1};
std::atomic<bool> forked{false};
std::atomic<bool> adaptive{true};  // this process is a fork of one that may have used threads

// After fork() only the forking thread exists, but libgomp's team bookkeeping still names the
// parent's threads: a parallel region in the child waits for them forever.
const bool fork_handler_installed = [] {
  pthread_atfork(nullptr, nullptr, [] { forked.store(true, std::memory_order_relaxed); });
  return true;
}();

using Clock = std::chrono::steady_clock;

// Runnable tasks of the whole system (the running and the waiting), from /proc/stat.
int system_runnable() {
  std::FILE* f = std::fopen("/proc/stat", "r");
  if (f == nullptr) return -1;
  char line[256];
  int running = -1;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::sscanf(line, "procs_running %d", &running) == 1) break;
  }
  std::fclose(f);
  return running;
}

// This process's threads: how many are runnable now, and their total run-queue wait (ns).
struct OwnThreads {
  int runnable = 0;
  long long wait_ns = 0;
  bool ok = false;
};
OwnThreads own_threads() {
  OwnThreads out;
  DIR* dir = opendir("/proc/self/task");
  if (dir == nullptr) return out;
  char path[320], buffer[512];
  while (const dirent* entry = readdir(dir)) {
    if (entry->d_name[0] == '.') continue;
    std::snprintf(path, sizeof path, "/proc/self/task/%s/schedstat", entry->d_name);
    if (std::FILE* f = std::fopen(path, "r")) {
      long long run = 0, wait = 0;
      if (std::fscanf(f, "%lld %lld", &run, &wait) == 2) {
        out.wait_ns += wait;
        out.ok = true;
      }
      std::fclose(f);
    }
    std::snprintf(path, sizeof path, "/proc/self/task/%s/stat", entry->d_name);
    if (std::FILE* f = std::fopen(path, "r")) {
      const std::size_t got = std::fread(buffer, 1, sizeof buffer - 1, f);
      buffer[got] = '\0';
      std::fclose(f);
      // The state follows the last ')' (the command name may hold parentheses).
      if (const char* close = std::strrchr(buffer, ')'); close != nullptr && close[1] == ' ') {
        out.runnable += close[2] == 'R';
      }
    }
  }
  closedir(dir);
  return out;
}

// The decision, shared by the process's threads (loops are called from one thread at a time in
// practice; the atomics keep concurrent callers safe, not coordinated).
struct Controller {
  std::atomic<int> current{0};        // threads the next loop uses; 0: not decided yet
  std::atomic<long long> next_ns{0};  // when to look again (steady clock, ns)
  long long window_start_ns = 0;
  long long window_wait_ns = 0;
  int window_threads = 0;
  long long backoff_ns = 1'000'000'000;  // after a failed try at more threads
  long long retry_ns = 0;                // when to try more threads again
};
Controller controller;

long long now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

constexpr long long window_ns = 100'000'000;  // 0.1 s
// Our threads may wait for a core up to this share of a window before we stop using them all:
// a parallel loop waits for its slowest thread, so waiting costs every thread's time.
constexpr double contended_share = 0.05;

// Whether other processes leave `want` (> 1) cores free.
bool cores_look_free(int want) {
  return free_cores() >= want;
}

int decide(int requested) {
  Controller& c = controller;
  const long long now = now_ns();
  const int current = c.current.load(std::memory_order_relaxed);
  if (current != 0 && now < c.next_ns.load(std::memory_order_relaxed)) return current;
  const OwnThreads own = own_threads();
  int next = current;
  if (current == 0) {  // the first loop: start from what the system looks like
    next = cores_look_free(requested) ? requested : 1;
    c.retry_ns = now + c.backoff_ns;
  } else if (own.ok && c.window_threads > 1) {
    const double waited = static_cast<double>(own.wait_ns - c.window_wait_ns);
    const double budget = contended_share * static_cast<double>(now - c.window_start_ns) *
                          static_cast<double>(c.window_threads);
    if (waited > budget) {  // our threads queued for cores: others hold them
      next = 1;
      c.retry_ns = now + c.backoff_ns;
      c.backoff_ns = std::min<long long>(8'000'000'000LL, 2 * c.backoff_ns);
    } else {
      c.backoff_ns = 1'000'000'000;
    }
  } else if (current == 1 && requested > 1 && now >= c.retry_ns) {
    next = requested;  // try again for one window; the wait decides
  }
  if (next > requested) next = requested;
  static const bool log = std::getenv("RESTITUTION_THREADS_LOG") != nullptr;
  if (log && next != current) {
    std::fprintf(stderr, "threads: %d -> %d at %.3f s (own wait in window %.1f ms)\n", current,
                 next, static_cast<double>(now % 1000000000000LL) * 1e-9,
                 static_cast<double>(own.wait_ns - c.window_wait_ns) * 1e-6);
  }
  c.window_start_ns = now;
  c.window_wait_ns = own.wait_ns;
  c.window_threads = next;
  c.current.store(next, std::memory_order_relaxed);
  c.next_ns.store(now + window_ns, std::memory_order_relaxed);
  return next;
}

}  // namespace

int allowed_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

int free_cores() {
  const int others = system_runnable() - own_threads().runnable;
  return std::max(1, allowed_cores() - std::max(0, others));
}

void set_max_threads(int threads) {
  requested_threads = std::max(0, threads);
}

int max_threads() {
  return requested_threads > 0 ? requested_threads : omp_get_max_threads();
}

int threads_used() {
  return most_used.load(std::memory_order_relaxed);
}

void set_adaptive_threads(bool on) {
  adaptive.store(on, std::memory_order_relaxed);
}

namespace engine {

int loop_threads() {
  if (forked.load(std::memory_order_relaxed)) return 1;
  const int requested = max_threads();
  if (requested <= 1) return 1;
  const int t = adaptive.load(std::memory_order_relaxed) ? decide(requested) : requested;
  int seen = most_used.load(std::memory_order_relaxed);
  while (t > seen && !most_used.compare_exchange_weak(seen, t)) {
  }
  return t;
}

}  // namespace engine
}  // namespace restitution

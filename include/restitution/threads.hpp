#pragma once
// How many threads restitution's long loops may use (the passes over the modes of long chains,
// the spectrum solver). Results are bit-identical for any thread count: every sum runs in fixed
// blocks in a fixed order.
//
// By default the count adapts to the machine while a run goes: up to the requested number, but
// one thread while other processes hold the cores (a parallel pass waits for its slowest thread,
// so a thread that shares its core with another process slows every pass). The decision reads
// the run-queue wait of this process's own threads (/proc/self/task/*/schedstat) and the
// system's runnable count (/proc/stat), every 0.1 s of passes; docs/performance.md has the
// measurements. In a process forked after threads were used, loops run on one thread: the
// OpenMP runtime cannot start threads there.
namespace restitution {

// The most threads this thread's calls may use; 0: OMP_NUM_THREADS, or every core (default).
void set_max_threads(int threads);
int max_threads();  // the value in force: what set_max_threads gave, or the default it means

// false: every loop uses max_threads() threads, whatever the load (benchmarks, tests); true: the
// default, adapting to the load as above. For this process.
void set_adaptive_threads(bool adaptive);

// The most threads any loop of this process has used so far (for reports).
int threads_used();

// The cores this process may run on (its CPU affinity: a Slurm task's share, say), and of those
// the ones other processes do not hold now: allowed_cores() less the system's runnable tasks
// that are not this process's threads (/proc/stat, /proc/self/task), at least 1. The default
// of `sweep --workers`, and what the adaptive thread count starts from.
int allowed_cores();
int free_cores();

}  // namespace restitution

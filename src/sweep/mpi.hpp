#pragma once
// A sweep over MPI ranks (`mpirun -np N restitution sweep SPEC --store FILE`): rank 0 plans,
// owns the store and hands out points, largest first, in chunks sized to ~50 ms of work; it
// also runs points on a thread of its own, so every rank computes. A point that fails is a
// failed row, not a failed job; a signal (mpirun forwards SIGINT and SIGTERM to every rank)
// stops the handing out, and what finished is stored.
#include <functional>
#include <string>

#include "sweep/runner.hpp"

namespace restitution::sweep {

// The world size mpirun (or srun with PMI) announced in the environment; 1 when not launched so.
int mpi_world_size();
bool have_mpi();  // this build has MPI (OpenMPI from Debian)

struct MpiSweepRequest {
  // Rank 0 only: reads the spec, plans, opens the store (any InputError is reported by rank 0
  // and every rank exits 2).
  std::function<SweepPlan()> plan;
  std::string store_path, store_field = "--store";
  bool retry_failed = false;
  // (Its should_stop is asked on every rank and thread: an atomic flag, a signal's.)
  SweepHooks hooks;
};

// Rank 0's counts (the other ranks return theirs: zero, with total 0). Throws InputError on rank
// 0 for bad input; on the other ranks that case returns with `stopped` and exit code 2 is the
// caller's to give (rank_error).
struct MpiSweepResult {
  int rank = 0, size = 1;
  bool rank_error = false;  // this rank saw rank 0 refuse the input
  SweepCounts counts;
  std::string store_note;  // rank 0: how many points were already stored
};
MpiSweepResult run_mpi(const MpiSweepRequest& request);

}  // namespace restitution::sweep

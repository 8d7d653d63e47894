// Threads (threads.hpp): results bit-identical for any count, the count as asked, and a process
// forked after threads were used still runs (libgomp cannot start threads in it: one thread).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include "restitution/hard_wall.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/threads.hpp"

using namespace restitution;

namespace {
// Pins the thread count for a scope (no adaptation to the load), then restores the default.
struct Pinned {
  explicit Pinned(int threads) : saved(max_threads()) {
    set_adaptive_threads(false);
    set_max_threads(threads);
  }
  ~Pinned() {
    set_max_threads(saved);
    set_adaptive_threads(true);
  }
  int saved;
};
}  // namespace

TEST(Threads, MaxThreadsIsWhatWasAsked) {
  const int saved = max_threads();
  set_max_threads(3);
  EXPECT_EQ(max_threads(), 3);
  set_max_threads(0);  // back to the OpenMP default
  EXPECT_GE(max_threads(), 1);
  set_max_threads(saved);
}

// Passes over >= 12288 modes run their blocks on threads, summed in a fixed order: the same bits
// on 1 and 2 threads (and 2 threads really ran).
TEST(Threads, BitIdenticalForAnyThreadCount) {
  const Chain c = homogeneous(16000);
  const Spectrum s = spectrum(c);
  HardWallOptions modes;  // the modes engine's threaded passes (convolution: tests/engine/)
  modes.engine = HardWallEngine::modes;
  HardWallResult one, two;
  {
    const Pinned pin(1);
    one = hard_wall(c, s, modes);
  }
  {
    const Pinned pin(2);
    two = hard_wall(c, s, modes);
  }
  EXPECT_GE(threads_used(), 2);
  EXPECT_EQ(one.eta, two.eta);
  EXPECT_EQ(one.impact_times, two.impact_times);
  EXPECT_EQ(one.impact_speeds, two.impact_speeds);
  // The general spectrum: fixed blocks of eigenvalue indices on the threads, whichever runs them.
  const Chain r = random_chain(3000, 3, 0.5, 0.5);
  Spectrum a, b;
  {
    const Pinned pin(1);
    a = general_spectrum(r);
  }
  {
    const Pinned pin(2);
    b = general_spectrum(r);
  }
  EXPECT_EQ(a.g, b.g);
  EXPECT_EQ(a.omega, b.omega);
}

// After a threaded run, a forked child runs a threaded-size chain to the end (with a deadline:
// before the fix it waited forever for the parent's threads).
TEST(Threads, ForkedChildDoesNotHang) {
  const Chain c = homogeneous(13000);
  const Spectrum s = spectrum(c);
  HardWallOptions modes;  // the engine with OpenMP threads
  modes.engine = HardWallEngine::modes;
  double parent_eta = 0;
  {
    const Pinned pin(2);
    parent_eta = hard_wall(c, s, modes).eta;
  }
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    alarm(300);  // a hang ends as SIGALRM
    set_max_threads(2);
    set_adaptive_threads(false);
    const double eta = hard_wall(c, s, modes).eta;
    _exit(eta == parent_eta && threads_used() >= 1 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "child killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

#pragma once
// Checkpoint files of long runs (HardWallOptions::checkpoint, SoftWallOptions::checkpoint): the
// whole state of a run, rewritten atomically (a temporary file, fsync, rename), so that after a
// kill -9 at any moment the file on disk is a whole checkpoint, and resume_hard_wall() /
// resume_soft_wall() continue to the same result, bit for bit, on the same build.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution {

// What a checkpoint file says about its run.
struct CheckpointInfo {
  std::string solver;   // "hard" or "soft"
  std::string version;  // of the build that wrote it
  std::string isa;      // the instruction set it was built for (the bits depend on it)
  Chain chain;
  double velocity = 1.0;        // v_c (a/t0)
  double zeta = 0.0;            // the soft wall's stiffness (m/t0^2); 0 for the hard wall
  std::string spectrum_solver;  // which solver gave the spectrum the run uses
  // The hard wall's own (for another solver's file they keep these values):
  Precision precision = Precision::standard;
  bool reference = false;                             // the reference search
  HardWallEngine engine = HardWallEngine::automatic;  // the engine (resolved in a hard wall's)
  std::size_t max_impacts = 0;  // the run's impact limit (0 for the soft wall: its default)
};
// Throws InputError("--resume") for a file that is not a whole checkpoint, or whose fields do
// not agree with each other (lengths, values, options, the spectrum against the chain).
CheckpointInfo read_checkpoint(const std::filesystem::path& file);

// Held for the whole of a run that writes checkpoints to `checkpoint`: an exclusive flock on an
// empty lock file beside it, ".<name>.restitution-lock", removed on release (the kernel drops the
// lock of a killed run). A second run on the same checkpoint then refuses at its start,
// InputError("--checkpoint", "<file> is being written by another run"), instead of the two
// replacing each other's file in turn. hard_wall(), soft_wall() and the resumes take it; a
// caller that takes it first (the CLI, before the spectrum) shares it with the runs on its own
// thread, while any other thread or process is refused.
class CheckpointLock {
 public:
  explicit CheckpointLock(const std::filesystem::path& checkpoint);
  ~CheckpointLock();
  CheckpointLock(const CheckpointLock&) = delete;
  CheckpointLock& operator=(const CheckpointLock&) = delete;
  // Whether a run elsewhere holds the lock on `checkpoint` now; creates nothing.
  static bool held(const std::filesystem::path& checkpoint);

 private:
  std::filesystem::path path_;
  unsigned long long device_ = 0, inode_ = 0;
};

// Whether `file` may be a run's checkpoint, checked before the run so that no work is lost:
// InputError("--checkpoint") when it is one of the run's `inputs` (its chain file), not a
// regular file (a FIFO, a directory), an existing file that is neither a checkpoint nor empty
// (unless `force`), or being written by another run now (a run holds a lock on its checkpoint
// while it runs). Creates and changes nothing.
void check_checkpoint_target(const std::filesystem::path& file, bool force,
                             const std::vector<std::filesystem::path>& inputs = {});
// InputError("--checkpoint", "<file> is being written by another run") when another run holds
// the lock on `file` now (check_checkpoint_target's last check, alone: a --resume file that is
// written on).
void check_checkpoint_free(const std::filesystem::path& file);
// Lets the run's first checkpoint replace the regular file at `file` though it is not a checkpoint
// (the caller's --force, after check_checkpoint_target); the file stays until that first write, so
// a run that ends before it leaves the file as it was.
void allow_replacing_checkpoint_target(const std::filesystem::path& file);

}  // namespace restitution

#pragma once
// Checkpoint files of long runs (HardWallOptions::checkpoint, SoftWallOptions::checkpoint): the
// whole state of a run, rewritten atomically (a temporary file, fsync, rename), so that after a
// kill -9 at any moment the file on disk is a whole checkpoint, and resume_hard_wall() /
// resume_soft_wall() continue to the same result, bit for bit, on the same build.
#include <cstddef>
#include <filesystem>
#include <string>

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
  Precision precision = Precision::standard;      // hard wall
  bool reference = false;                         // hard wall: the reference search
  HardWallEngine engine = HardWallEngine::modes;  // hard wall: the engine (resolved)
};
// Throws InputError("--resume") for a file that is not a whole checkpoint.
CheckpointInfo read_checkpoint(const std::filesystem::path& file);

}  // namespace restitution

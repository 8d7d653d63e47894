// Checkpoints (checkpoint.hpp): a run stopped part-way and resumed from its checkpoint gives the
// uninterrupted run's result bit for bit (hard wall on both paths and in both precisions, soft
// wall); the file names its run; a damaged or foreign file is refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "restitution/checkpoint.hpp"
#include "restitution/errors.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/soft_wall.hpp"

using namespace restitution;

namespace {

// Stops a run after `impacts` impacts (as Ctrl-C would).
struct StopAfter : Observer {
  explicit StopAfter(std::size_t impacts) : left(impacts) {}
  std::size_t left;
  bool keep_going(const State&) override { return left-- > 0; }
};

std::filesystem::path scratch(const char* name) {
  return std::filesystem::temp_directory_path() /
         (std::string("restitution_test_") + name + "_" + std::to_string(::getpid()));
}

void expect_same(const HardWallResult& a, const HardWallResult& b) {
  EXPECT_EQ(a.eta, b.eta);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.energy_error, b.energy_error);
  EXPECT_EQ(a.impact_times, b.impact_times);
  EXPECT_EQ(a.impact_speeds, b.impact_speeds);
  EXPECT_EQ(a.passes, b.passes);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.grazes, b.grazes);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
}

}  // namespace

TEST(Checkpoint, HardWallResumesBitForBit) {
  struct Case {
    Chain chain;
    bool reference;
    Precision precision;
    HardWallEngine engine = HardWallEngine::modes;
  };
  for (const Case& c :
       {Case{homogeneous(3000), false, Precision::standard},
        Case{cushioned(801, 0.05), false, Precision::standard},
        Case{random_chain(400, 3, 0.5, 0.3), true, Precision::standard},
        Case{homogeneous(400), true, Precision::extended},
        // The convolution engine: its grids, open cells and relaxed outputs (the kernel and its
        // spectra are recomputed on resume, in the same batches).
        Case{homogeneous(6000), false, Precision::standard, HardWallEngine::convolution},
        Case{cushioned(601, 0.3), false, Precision::standard, HardWallEngine::convolution}}) {
    const Spectrum s = spectrum(c.chain);
    HardWallOptions o;
    o.reference = c.reference;
    o.precision = c.precision;
    o.engine = c.engine;
    const HardWallResult whole = hard_wall(c.chain, s, o);
    const auto file = scratch("hard");
    o.checkpoint = file;
    StopAfter stop(whole.collisions / 3);
    const HardWallResult part = hard_wall(c.chain, s, o, &stop);
    ASSERT_EQ(part.stop_reason, StopReason::interrupted) << c.chain.name;
    EXPECT_LT(part.collisions, whole.collisions);
    const CheckpointInfo info = read_checkpoint(file);
    EXPECT_EQ(info.solver, "hard");
    EXPECT_EQ(info.chain.springs, c.chain.springs);
    // Twice: a second stop and resume from the resumed run's own checkpoint.
    StopAfter again(whole.collisions / 3);
    const HardWallResult middle = resume_hard_wall(file, {}, 0.0, &again);
    ASSERT_EQ(middle.stop_reason, StopReason::interrupted);
    const HardWallResult resumed = resume_hard_wall(file);
    expect_same(resumed, whole);
    std::filesystem::remove(file);
  }
}

TEST(Checkpoint, SoftWallResumesBitForBit) {
  const Chain c = homogeneous(200);
  const Spectrum s = spectrum(c);
  SoftWallOptions o;
  o.zeta = 100.0;
  const SoftWallResult whole = soft_wall(c, s, o);
  const auto file = scratch("soft");
  o.checkpoint = file;
  StopAfter stop(whole.collisions);  // about half the switches (two per contact)
  ASSERT_EQ(soft_wall(c, s, o, &stop).stop_reason, StopReason::interrupted);
  const SoftWallResult resumed = resume_soft_wall(file);
  EXPECT_EQ(resumed.eta, whole.eta);
  EXPECT_EQ(resumed.collisions, whole.collisions);
  EXPECT_EQ(resumed.energy_error, whole.energy_error);
  EXPECT_EQ(resumed.impact_times, whole.impact_times);
  EXPECT_EQ(resumed.contact_ends, whole.contact_ends);
  EXPECT_EQ(resumed.passes, whole.passes);
  EXPECT_EQ(read_checkpoint(file).zeta, 100.0);
  EXPECT_THROW(resume_hard_wall(file), InputError);  // a soft-wall checkpoint is not a hard one
  std::filesystem::remove(file);
}

TEST(Checkpoint, DamagedFilesAreRefused) {
  const Chain c = homogeneous(100);
  HardWallOptions o;
  const auto file = scratch("damaged");
  o.checkpoint = file;
  StopAfter stop(10);
  hard_wall(c, spectrum(c), o, &stop);
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 100u);
  for (const std::size_t at : {std::size_t{3}, bytes.size() / 2, bytes.size() - 1}) {
    std::string copy = bytes;
    copy[at] = static_cast<char>(copy[at] ^ 0x5a);
    std::ofstream(file, std::ios::binary) << copy;
    EXPECT_THROW(resume_hard_wall(file), InputError) << "byte " << at;
  }
  std::ofstream(file, std::ios::binary) << bytes.substr(0, bytes.size() / 2);  // cut short
  EXPECT_THROW(read_checkpoint(file), InputError);
  std::filesystem::remove(file);
  EXPECT_THROW(read_checkpoint(file), InputError);  // missing
}

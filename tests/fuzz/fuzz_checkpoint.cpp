// libFuzzer harness: checkpoint files (checkpoint.hpp). The input becomes a file whose checksum
// the harness seals (FNV-1a over all but its last 8 bytes, as checkpoint_io.cpp writes it), so
// that the fuzzer gets past the checksum to the header, the lengths and the values; then
// read_checkpoint() and a resume of a few impacts as each solver (the file's own engine), its
// searches capped at a few hundred evaluations (the header's max_passes, lowered where the
// header can be walked: a search of 10^6 evaluations on a nonsense state is the documented
// horizon, not a finding, but would be a timeout here). An
// InputError with a one-line message naming --resume (or --checkpoint) is the only acceptable
// failure: a crash, another exception, a sanitizer report, a leak, a hang or a huge allocation
// is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "restitution/checkpoint.hpp"
#include "restitution/errors.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/soft_wall.hpp"

namespace {

// Stops a resumed run after a few impacts (as Ctrl-C would).
struct StopAfter : restitution::Observer {
  std::size_t left = 3;
  bool keep_going(const restitution::State&) override { return left-- > 0; }
};

std::filesystem::path scratch_file() {
  // tmpfs where there is one: every resume rewrites its checkpoint (fsync included).
  const std::filesystem::path shm = "/dev/shm";
  const std::filesystem::path dir =
      std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
  return dir / ("restitution_fuzz_checkpoint_" + std::to_string(::getpid()));
}

void check(const restitution::InputError& e) {
  const std::string what = e.what();
  if ((e.field() != "--resume" && e.field() != "--checkpoint") ||
      what.find('\n') != std::string::npos || what.size() > 2000)
    std::abort();  // an error a user could not read
}

// The max_passes fields of the options block after the header (checkpoint_io.cpp writes the
// header; the options block is one for both walls, the hard wall's fields then the soft wall's:
// hard_wall_run.cpp and soft_wall_engine.cpp write it), each capped at `cap` (the soft wall's 0,
// its automatic 10^6, too); nothing when the lengths do not lead there.
void cap_searches(std::string& bytes, std::uint64_t cap) {
  std::size_t at = 12;  // the magic and the format
  const auto u64 = [&](std::size_t where, std::uint64_t& out) {
    if (where + 8 > bytes.size()) return false;
    std::memcpy(&out, bytes.data() + where, 8);
    return true;
  };
  const auto array = [&](std::uint64_t element) {
    std::uint64_t count = 0;
    if (!u64(at, count) || count > bytes.size() / element) return false;
    at += 8 + count * element;
    return at <= bytes.size();
  };
  for (const std::uint64_t element : {1, 1, 1, 8, 8}) {  // solver, version, isa, masses, springs
    if (!array(element)) return;
  }
  at += 8;                                            // spacing
  for (const std::uint64_t element : {1, 8, 8, 1}) {  // name, omega, g, the spectrum's solver
    if (!array(element)) return;
  }
  at += 8 + 8 + 8 + 12 + 8 + 8;  // completeness, weight counts, scaling, velocity, max_impacts
  const std::size_t hard = at, soft = at + 8 + 4 + 1 + 4 + 8 + 8 + 8 + 8 + 8;
  for (const std::size_t field : {hard, soft}) {
    std::uint64_t passes = 0;
    if (!u64(field, passes)) return;
    if (passes > cap || (field == soft && passes == 0)) std::memcpy(bytes.data() + field, &cap, 8);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = scratch_file();
  std::string bytes(reinterpret_cast<const char*>(data), size);
  cap_searches(bytes, 300);
  if (bytes.size() >= 16) {
    std::uint64_t sum = 0xcbf29ce484222325ULL;
    for (std::size_t i = 0; i + 8 < bytes.size(); ++i) {
      sum ^= static_cast<unsigned char>(bytes[i]);
      sum *= 0x100000001b3ULL;
    }
    std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
  }
  for (int solver = 0; solver < 2; ++solver) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;  // (a resume rewrites it)
    try {
      restitution::read_checkpoint(file);
      StopAfter stop;
      if (solver == 0) {
        restitution::resume_hard_wall(file, {}, 0.0, &stop);
      } else {
        restitution::resume_soft_wall(file, {}, 0.0, &stop);
      }
    } catch (const restitution::InputError& e) {
      check(e);
    }
  }
  std::filesystem::remove(file);
  return 0;
}

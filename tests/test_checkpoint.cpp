// Checkpoints (checkpoint.hpp): a run stopped part-way and resumed from its checkpoint gives the
// uninterrupted run's result bit for bit (hard wall on both paths and in both precisions, soft
// wall); the file names its run; a damaged or foreign file is refused, and so is one whose
// checksum is valid but whose fields do not agree with each other.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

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

namespace {

// A checkpoint's bytes with its fields walked in order (the header of checkpoint_io.cpp, then the
// options block of hard_wall_run.cpp and soft_wall_engine.cpp, then the engine's state), to
// change one field and seal the file again with a valid FNV-1a checksum: what the reader must
// then refuse is the contents, not the checksum.
class Rewriter {
 public:
  explicit Rewriter(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    bytes_.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::size_t at() const { return at_; }
  std::size_t skip(std::size_t size) {
    const std::size_t field = at_;
    at_ += size;
    return field;
  }
  // An array's (or a string's) offset: its count, then count * element bytes.
  std::size_t array(std::size_t element) {
    const std::size_t field = at_;
    at_ += 8 + get<std::uint64_t>(field) * element;
    return field;
  }
  template <class T>
  T get(std::size_t at) const {
    T value;
    std::memcpy(&value, bytes_.data() + at, sizeof(T));
    return value;
  }
  template <class T>
  void set(std::size_t at, T value) {
    std::memcpy(bytes_.data() + at, &value, sizeof(T));
  }
  // The array at `field` given `count` elements: its data cut, or padded with zero bytes.
  void resize(std::size_t field, std::size_t element, std::uint64_t count) {
    const std::uint64_t old = get<std::uint64_t>(field);
    const std::size_t data = field + 8;
    if (count < old) {
      bytes_.erase(data + count * element, (old - count) * element);
    } else {
      bytes_.insert(data + old * element, (count - old) * element, '\0');
    }
    set<std::uint64_t>(field, count);
  }
  void write(const std::filesystem::path& file) const {
    std::string out = bytes_;
    std::uint64_t sum = 0xcbf29ce484222325ULL;
    for (std::size_t i = 0; i + 8 < out.size(); ++i) {
      sum ^= static_cast<unsigned char>(out[i]);
      sum *= 0x100000001b3ULL;
    }
    std::memcpy(out.data() + out.size() - 8, &sum, 8);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << out;
  }

 private:
  std::string bytes_;
  std::size_t at_ = 12;  // the magic and the format
};

// Where the header's fields are (read_header's order), and the options block's after it.
struct HeaderFields {
  std::size_t solver, masses, springs, spacing, omega, g, spectrum_solver, long_double_weights,
      scaling, velocity, max_impacts, max_passes, precision, reference, engine, every, zeta,
      soft_velocity, state;
};
HeaderFields walk_header(Rewriter& w) {
  HeaderFields f{};
  f.solver = w.array(1);
  w.array(1);  // version
  w.array(1);  // isa
  f.masses = w.array(8);
  f.springs = w.array(8);
  f.spacing = w.skip(8);
  w.array(1);  // the chain's name
  f.omega = w.array(8);
  f.g = w.array(8);
  f.spectrum_solver = w.array(1);
  w.skip(8);  // completeness_error
  f.long_double_weights = w.skip(8);
  w.skip(8);  // twisted_weights
  f.scaling = w.skip(12);
  f.velocity = w.skip(8);
  f.max_impacts = w.skip(8);
  f.max_passes = w.skip(8);
  f.precision = w.skip(4);
  f.reference = w.skip(1);
  f.engine = w.skip(4);
  w.skip(8);  // extended_modes
  f.every = w.skip(8);
  f.zeta = w.skip(8);
  f.soft_velocity = w.skip(8);
  w.skip(16);  // the soft wall's max_impacts, max_passes
  f.state = w.at();
  return f;
}

// A checkpoint of a run stopped after a few impacts.
std::filesystem::path checkpoint_of(const char* kind, const std::filesystem::path& file) {
  const std::string k = kind;
  StopAfter stop(6);
  if (k == "soft") {
    SoftWallOptions o;
    o.zeta = 10.0;
    o.checkpoint = file;
    const Chain c = homogeneous(12);
    soft_wall(c, spectrum(c), o, &stop);
  } else {
    HardWallOptions o;
    o.engine = k == "convolution" ? HardWallEngine::convolution : HardWallEngine::modes;
    o.checkpoint = file;
    const Chain c = cushioned(12, 0.3);
    hard_wall(c, spectrum(c, SpectrumSolver::general), o, &stop);
  }
  return file;
}

// Resumes `file` as its solver for a few impacts; the InputError's message, or "" when it was
// accepted.
std::string resume_error(const std::filesystem::path& file, const std::string& solver) {
  try {
    read_checkpoint(file);
    StopAfter stop(2);
    if (solver == "soft") {
      resume_soft_wall(file, {}, 0.0, &stop);
    } else {
      resume_hard_wall(file, {}, 0.0, &stop);
    }
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--resume") << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    return e.what();
  }
  return "";
}

}  // namespace

// A valid checksum over bad contents: every field checked against the others, each class of
// fault refused with one line naming the file, on every engine (the empty g once crashed all
// three).
TEST(Checkpoint, BadFieldsUnderAValidChecksumAreRefused) {
  using Edit = std::function<void(Rewriter&, const HeaderFields&)>;
  struct Case {
    const char* what;
    Edit edit;
    const char* expect;      // a part of the message
    bool hard_only = false;  // a field only the hard wall's checks read
  };
  const std::vector<Case> header_cases = {
      {"empty g", [](Rewriter& w, const HeaderFields& f) { w.resize(f.g, 8, 0); }, "g has 0"},
      {"short omega", [](Rewriter& w, const HeaderFields& f) { w.resize(f.omega, 8, 11); },
       "omega has 11"},
      {"NaN omega",
       [](Rewriter& w, const HeaderFields& f) {
         w.set(f.omega + 8 + 3 * 8, std::numeric_limits<double>::quiet_NaN());
       },
       "omega is not positive"},
      {"omega off the chain",
       [](Rewriter& w, const HeaderFields& f) {
         for (std::size_t j = 1; j < 12; ++j)
           w.set(f.omega + 8 + 8 * j, w.get<double>(f.omega + 8 + 8 * j) * 1.001);
       },
       "trace"},
      {"g off the chain",
       [](Rewriter& w, const HeaderFields& f) {
         w.set(f.g + 8 + 8 * 5, w.get<double>(f.g + 8 + 8 * 5) * 1.01);
       },
       "g_j"},
      {"negative mass",
       [](Rewriter& w, const HeaderFields& f) { w.set(f.masses + 8 + 8 * 2, -1.0); }, "masses[2]"},
      {"too many weights",
       [](Rewriter& w, const HeaderFields& f) { w.set<std::uint64_t>(f.long_double_weights, 13); },
       "special weights"},
      {"precision out of range",
       [](Rewriter& w, const HeaderFields& f) { w.set<int>(f.precision, 7); }, "not one of"},
      {"engine out of range", [](Rewriter& w, const HeaderFields& f) { w.set<int>(f.engine, -3); },
       "not one of"},
      {"a flag of 2",
       [](Rewriter& w, const HeaderFields& f) { w.set<std::uint8_t>(f.reference, 2); },
       "neither 0 nor 1"},
      {"infinite velocity",
       [](Rewriter& w, const HeaderFields& f) {
         w.set(f.velocity, std::numeric_limits<double>::infinity());
         w.set(f.soft_velocity, std::numeric_limits<double>::infinity());
       },
       "velocity is not positive"},
      {"no checkpoint interval", [](Rewriter& w, const HeaderFields& f) { w.set(f.every, 0.0); },
       "checkpoint_every", true},
      {"another scaling", [](Rewriter& w, const HeaderFields& f) { w.set<int>(f.scaling, 2); },
       "scaling"},
      {"an unknown solver",
       [](Rewriter& w, const HeaderFields& f) { w.set<char>(f.solver + 8, 'x'); },
       "unknown solver"},
  };
  const auto file = scratch("fields");
  const auto bad = scratch("fields_bad");
  for (const char* kind : {"modes", "convolution", "soft"}) {
    const std::string solver = std::string(kind) == "soft" ? "soft" : "hard";
    checkpoint_of(kind, file);
    ASSERT_EQ(resume_error(file, solver), "") << kind;  // the file as written is fine
    checkpoint_of(kind, file);
    for (const Case& c : header_cases) {
      if (c.hard_only && solver != "hard") continue;
      Rewriter w(file);
      const HeaderFields f = walk_header(w);
      c.edit(w, f);
      w.write(bad);
      const std::string error = resume_error(bad, solver);
      EXPECT_NE(error.find(c.expect), std::string::npos) << kind << ", " << c.what << ": " << error;
      EXPECT_NE(error.find(bad.string()), std::string::npos) << error;
    }
  }
  // Options of the solver's own.
  {
    checkpoint_of("modes", file);
    Rewriter w(file);
    const HeaderFields f = walk_header(w);
    w.set<std::uint64_t>(f.max_impacts, 2);  // fewer than the run has made
    w.write(bad);
    EXPECT_NE(resume_error(bad, "hard").find("more impacts than"), std::string::npos);
    Rewriter x(file);
    walk_header(x);
    x.set<int>(f.engine, 0);  // automatic: never written unresolved
    x.write(bad);
    EXPECT_NE(resume_error(bad, "hard").find("not resolved"), std::string::npos);
  }
  {
    checkpoint_of("soft", file);
    Rewriter w(file);
    const HeaderFields f = walk_header(w);
    w.set(f.zeta, 1e300);  // beyond any wall this chain allows
    w.write(bad);
    EXPECT_NE(resume_error(bad, "soft").find("zeta"), std::string::npos);
  }
  std::filesystem::remove(file);
  std::filesystem::remove(bad);
}

// The same for the saved states: lengths, values, the run's counts and clock.
TEST(Checkpoint, BadStatesUnderAValidChecksumAreRefused) {
  const auto file = scratch("states");
  const auto bad = scratch("states_bad");
  const auto expect_refused = [&](const char* kind, const std::string& solver,
                                  const std::function<void(Rewriter&)>& edit, const char* expect) {
    checkpoint_of(kind, file);
    Rewriter w(file);
    walk_header(w);
    edit(w);
    w.write(bad);
    const std::string error = resume_error(bad, solver);
    EXPECT_NE(error.find(expect), std::string::npos) << kind << ": " << error;
  };
  // The modes engine: its precision's size, then amplitudes re, im, phases cos, sin, tau, ...
  const auto amplitudes = [](Rewriter& w) {
    w.skip(4);
    return w.array(8);
  };
  expect_refused(
      "modes", "hard", [&](Rewriter& w) { w.resize(amplitudes(w), 8, 3); }, "has 3 entries");
  expect_refused(
      "modes", "hard",
      [&](Rewriter& w) { w.set(amplitudes(w) + 8, std::numeric_limits<double>::infinity()); },
      "energy");
  expect_refused(
      "modes", "hard", [&](Rewriter& w) { w.set(amplitudes(w) + 16, 1e6); }, "energy");
  expect_refused(
      "modes", "hard", [&](Rewriter& w) { w.set<std::uint32_t>(w.skip(4), 16); }, "precision");
  // The convolution engine: marker, inputs, two outputs, open cells, then ref_cell, ref_frac,
  // time, Y, V, S_J, E, tau, speed, impulse, E_0, evaluations, impact lists.
  const auto run_fields = [](Rewriter& w) {
    w.skip(4);
    for (int a = 0; a < 4; ++a) w.array(8);
    return w.at();
  };
  expect_refused(
      "convolution", "hard", [&](Rewriter& w) { w.set<long long>(run_fields(w), 1LL << 60); },
      "reference cell");
  expect_refused(
      "convolution", "hard",
      [&](Rewriter& w) {
        w.set(run_fields(w) + 16 + 16 + 16 + 16 + 8 + 8, std::numeric_limits<double>::quiet_NaN());
      },
      "next impact");
  expect_refused(
      "convolution", "hard",
      [&](Rewriter& w) { w.set<long double>(run_fields(w) + 16 + 16 + 16, 5.0L); },
      "c.m. velocity");
  expect_refused(
      "convolution", "hard",
      [&](Rewriter& w) {
        w.skip(4);
        w.set(w.array(8) + 8, std::numeric_limits<double>::quiet_NaN());
      },
      "grid");
  // The soft wall: contact flag, amplitudes re, im, phases cos, sin, tau, c.m., E_0, bounds,
  // flight, then the clock and impact times, contact ends, speeds.
  expect_refused(
      "soft", "soft", [&](Rewriter& w) { w.set<std::uint8_t>(w.skip(1), 7); }, "neither 0 nor 1");
  const auto soft_run = [](Rewriter& w) {
    w.skip(1);
    for (int a = 0; a < 4; ++a) w.array(8);
    w.skip(8 + 8 + 8 + 8 + 32 + 9 * 8 + 2 * 8);
    return w.at();
  };
  expect_refused(
      "soft", "soft",
      [&](Rewriter& w) {
        w.skip(1);
        for (int a = 0; a < 4; ++a) w.array(8);
        w.set(w.skip(8) + 8 * 3, 2.0);  // E_0
      },
      "initial energy");
  expect_refused(
      "soft", "soft",
      [&](Rewriter& w) {
        soft_run(w);
        w.skip(16);  // the clock
        const std::size_t times = w.array(8);
        w.resize(w.array(8), 8, w.get<std::uint64_t>(times) + 1);
      },
      "contacts");
  expect_refused(
      "soft", "soft", [&](Rewriter& w) { w.set<long double>(soft_run(w), 1e9L); }, "clock");
  std::filesystem::remove(file);
  std::filesystem::remove(bad);
}

// The spectra the solvers give pass the checks for every kind of chain (no false refusals):
// presets, disorder in masses and springs, extreme units (scaled runs), each spectrum solver.
TEST(Checkpoint, EveryChainsSpectrumPassesTheChecks) {
  const auto file = scratch("chains");
  std::vector<std::pair<Chain, SpectrumSolver>> cases;
  for (const SpectrumSolver s : {SpectrumSolver::general, SpectrumSolver::lapack}) {
    cases.push_back({cushioned(301, 0.01), s});
    cases.push_back({random_chain(200, 5, 0.9, 0.9), s});
    cases.push_back({random_chain(64, 9, 0.5, 0.0), s});
    cases.push_back({homogeneous(3), s});
  }
  cases.push_back({homogeneous(1000, 1e-30), SpectrumSolver::closed_form});
  cases.push_back({homogeneous(500, 1e25), SpectrumSolver::automatic});
  for (const auto& [chain, solver] : cases) {
    HardWallOptions o;
    o.checkpoint = file;
    o.engine = HardWallEngine::modes;
    StopAfter stop(3);
    hard_wall(chain, spectrum(chain, solver), o, &stop);
    EXPECT_EQ(resume_error(file, "hard"), "") << chain.name;
    SoftWallOptions s;
    s.zeta = chain.springs.front();
    s.checkpoint = file;
    StopAfter soft_stop(3);
    soft_wall(chain, spectrum(chain, solver), s, &soft_stop);
    EXPECT_EQ(resume_error(file, "soft"), "") << chain.name;
  }
  std::filesystem::remove(file);
}

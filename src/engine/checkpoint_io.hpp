#pragma once
// The generic part of a checkpoint file (checkpoint.hpp): the magic and the format, a header
// (solver, version, instruction set, the chain, its spectrum, the scaling), then the sections
// of the run's owners, each written and read by its owner alone (LAMMPS's write_restart per
// fix): the solver's options, then its engine's state. Values are raw, in this machine's
// representation (a checkpoint is resumed by the same build); an FNV-1a checksum of all before
// it ends the file. Written to a new temporary file beside the target, fsync'ed, renamed over it
// and the directory fsync'ed, so that the file on disk is always a whole checkpoint, old or new;
// the target must be new, empty or a checkpoint (files.hpp's output-safety rule). This file
// knows no solver: a section's fields are its owner's.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "engine/aligned_vector.hpp"
#include "engine/scaling.hpp"
#include "restitution/chain.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution::engine {

inline constexpr char checkpoint_magic[8] = {'R', 'S', 'T', 'C', 'K', 'P', 'T', '\n'};
inline constexpr std::uint32_t checkpoint_format = 1;

// An open file descriptor, closed with its owner (also when a constructor throws part-way).
class FileDescriptor {
 public:
  FileDescriptor() = default;
  explicit FileDescriptor(int fd) noexcept : fd_(fd) {}
  ~FileDescriptor();
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  FileDescriptor& operator=(FileDescriptor&& other) noexcept {
    std::swap(fd_, other.fd_);
    return *this;
  }
  int get() const noexcept { return fd_; }
  int release() noexcept { return std::exchange(fd_, -1); }
  bool open() const noexcept { return fd_ >= 0; }
  void close() noexcept;

 private:
  int fd_ = -1;
};

// Whether `path` is a regular file that is empty or begins as a checkpoint: what a checkpoint
// may replace without --force.
bool is_checkpoint_or_empty(const std::filesystem::path& path);

// Streams to `path`.tmp as it goes (a checkpoint of 10^8 particles is ~10 GB: never held in
// memory twice), with the checksum kept running; commit() makes it the file at `path`.
class CheckpointWriter {
 public:
  explicit CheckpointWriter(const std::filesystem::path& path);  // the magic and the format first
  ~CheckpointWriter();  // without commit(): the temporary file is removed
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    append(&value, sizeof(T));
  }
  template <class T, class A>
  void put(const std::vector<T, A>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put(static_cast<std::uint64_t>(values.size()));
    append(values.data(), values.size() * sizeof(T));
  }
  // Raw values, no count: a long array written in pieces after its count (put(uint64_t)); read
  // back as one vector.
  template <class T>
  void put_values(const T* values, std::size_t count) {
    static_assert(std::is_trivially_copyable_v<T>);
    append(values, count * sizeof(T));
  }
  void put(const std::string& text);
  void put(const Chain& chain);
  void put(const Spectrum& spectrum);
  // transfer() is put() here and get() in the reader, so that a state's field list is written
  // once, as a template over the two, and cannot fall out of order between saving and loading.
  template <class T>
  void transfer(const T& value) {
    put(value);
  }
  // Appends the checksum and replaces the target atomically (fsync, rename, fsync).
  void commit();

 private:
  std::string target_, temporary_;
  FileDescriptor fd_;
  std::uint64_t sum_;
  std::vector<unsigned char> buffer_;
  void append(const void* data, std::size_t size);
  void flush();
};

class CheckpointReader {
 public:
  // Checks magic, format and checksum in one pass over the file, then reads it in a second
  // (InputError naming --resume); the file is never held in memory whole.
  explicit CheckpointReader(const std::filesystem::path& path);
  template <class T>
  void get(T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    if constexpr (std::is_same_v<T, bool>) {
      // A byte other than 0 or 1 read as a bool would be undefined behaviour.
      unsigned char byte = 0;
      take(&byte, 1);
      if (byte > 1) invalid("a flag holds " + std::to_string(byte) + ", neither 0 nor 1");
      value = byte == 1;
    } else if constexpr (NamedEnum<T>) {
      std::underlying_type_t<T> raw{};
      take(&raw, sizeof raw);
      bool known = false;
      for (const auto& entry : EnumNames<T>::table)
        known = known || static_cast<std::underlying_type_t<T>>(entry.first) == raw;
      if (!known) invalid("an option holds " + std::to_string(raw) + ", not one of its values");
      value = static_cast<T>(raw);
    } else {
      take(&value, sizeof(T));
    }
  }
  template <class T, class A>
  void get(std::vector<T, A>& values) {
    std::uint64_t size = 0;
    get(size);
    if (size > left_ / sizeof(T)) corrupt();
    values.resize(static_cast<std::size_t>(size));
    take(values.data(), values.size() * sizeof(T));
  }
  void get(std::string& text);
  void get(Chain& chain);
  void get(Spectrum& spectrum);
  template <class T>
  void transfer(T& value) {  // get(), as the writer's transfer() is put()
    get(value);
  }
  template <class T>
  T get() {
    T value{};
    get(value);
    return value;
  }
  bool done() const noexcept { return left_ == 0; }
  const std::string& source() const noexcept { return source_; }

  // What was read, checked against the rest of the checkpoint before any of it is used: each
  // failure is InputError("--resume", "<file>: <what>").
  [[noreturn]] void invalid(const std::string& what) const;
  void require(bool ok, const std::string& what) const {
    if (!ok) invalid(what);
  }
  template <class V>
  void require_size(const V& values, std::size_t size, const char* what) const {
    if (values.size() != size)
      invalid(std::string(what) + " has " + std::to_string(values.size()) + " entries, expected " +
              std::to_string(size));
  }
  void require_positive_finite(double x, const char* what) const {
    require(x > 0 && x < std::numeric_limits<double>::infinity(),
            std::string(what) + " is not positive and finite");
  }
  // Every value finite (a scalar, or each element of an array).
  template <class V>
  void require_finite(const V& values, const char* what) const {
    if constexpr (std::is_arithmetic_v<V>) {
      if (!std::isfinite(values)) invalid(std::string(what) + " is not finite");
    } else {
      for (const auto& x : values)
        if (!std::isfinite(x)) invalid(std::string(what) + " holds a value that is not finite");
    }
  }
  // Every value finite with |x| <= limit (NaN fails).
  template <class V, class T>
  void require_within(const V& values, T limit, const char* what) const {
    for (const auto& x : values)
      if (!(std::abs(x) <= limit))
        invalid(std::string(what) + " holds a value beyond what the run's energy allows");
  }

 private:
  FileDescriptor fd_;
  std::size_t left_ = 0;  // payload bytes not yet taken (checksum excluded)
  std::vector<unsigned char> buffer_;
  std::size_t buffered_ = 0, at_ = 0;  // buffer_[at_, buffered_) read but not taken
  std::string source_;
  void take(void* out, std::size_t size);
  [[noreturn]] void corrupt() const;
};

// A section of a checkpoint: one owner's fields, in the order its owner writes them.
class CheckpointSection {
 public:
  virtual void save(CheckpointWriter& w) const = 0;

 protected:
  ~CheckpointSection() = default;
};

// What every checkpoint of a run begins with, in the caller's units: the solver's name, its
// inputs and the scaling the engine ran under (scaling.hpp), then the solver's options section.
// The engine's state section follows it in the file.
struct CheckpointHeader {
  std::string solver;
  const Chain* chain = nullptr;
  const Spectrum* spectrum = nullptr;
  Scaling scaling;
  const CheckpointSection* options = nullptr;  // the solver's (may be null: no options section)
};
void write_header(CheckpointWriter& w, const CheckpointHeader& header);

// A whole checkpoint at `path`: the header, the engine's state section (`state(w)`), the
// checksum, replacing the file atomically.
template <class State>
void write_checkpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                      State&& state) {
  CheckpointWriter w(path);
  write_header(w, header);
  state(w);
  w.commit();
}

// The header read back (its generic part: the options section is the solver's to read next).
struct LoadedCheckpoint {
  std::string solver;
  std::string version, isa;  // of the build that wrote it
  Chain chain;
  Spectrum spectrum;
  Scaling scaling;
};
// Reads the generic header and checks its fields against each other (lengths, finite values,
// the spectrum against the chain): InputError("--resume") naming what is wrong. The solver's
// sections follow in `r`.
void read_header(CheckpointReader& r, LoadedCheckpoint& out);

// A file of another solver than `solver`: InputError("--resume", "<file> is a checkpoint of
// `<its solver>`"), or unknown_solver() for a name that is not plain text.
void require_solver(const CheckpointReader& r, const LoadedCheckpoint& c, std::string_view solver);
// A header naming no solver the reader knows.
[[noreturn]] void unknown_solver(const CheckpointReader& r, const std::string& solver);

// The stored scaling against the one its chain and a solver's options give (scaling_for): a
// solver's options section checks it once it has read the velocity and zeta.
void check_scaling(const CheckpointReader& r, const LoadedCheckpoint& c, double velocity,
                   double zeta = 0.0);

// The last section read: nothing may follow it.
void require_end(const CheckpointReader& r);

// A resumed run's impact list: times and speeds as long as each other, at most `max_impacts`,
// finite, the times ascending from t_1 = 0.
void check_impacts(const CheckpointReader& r, const std::vector<double>& times,
                   const std::vector<double>& speeds, std::size_t max_impacts);

}  // namespace restitution::engine

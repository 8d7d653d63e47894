#pragma once
// The bytes of a checkpoint file (checkpoint.hpp): a header (magic, format, solver, version,
// instruction set), then the run's inputs and state as raw values in this machine's
// representation (a checkpoint is resumed by the same build), then an FNV-1a checksum of all
// before it. Written to a new temporary file beside the target, fsync'ed, renamed over it and
// the directory fsync'ed, so that the file on disk is always a whole checkpoint, old or new; the
// target must be new, empty or a checkpoint (files.hpp's output-safety rule).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "engine/aligned_vector.hpp"
#include "engine/scaling.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/soft_wall.hpp"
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

// What a checkpoint says about its run, in the caller's units: the solver, its inputs, the
// resolved options and the scaling the engine ran under (scaling.hpp). The engine's state follows
// it in the file.
struct CheckpointHeader {
  std::string solver;  // "hard" or "soft"
  const Chain* chain = nullptr;
  const Spectrum* spectrum = nullptr;
  Scaling scaling;
  HardWallOptions hard;  // solver "hard"
  SoftWallOptions soft;  // solver "soft"
};
void write_header(CheckpointWriter& w, const CheckpointHeader& header);

// The same, read back: it owns what the header points to.
struct LoadedCheckpoint {
  std::string version, isa;  // of the build that wrote it
  Chain chain;
  Spectrum spectrum;
  CheckpointHeader header;  // chain and spectrum point into this object: do not copy it
  LoadedCheckpoint() = default;
  LoadedCheckpoint(const LoadedCheckpoint&) = delete;
  LoadedCheckpoint& operator=(const LoadedCheckpoint&) = delete;
};
// Reads the header and checks every field against the others (lengths, finite values, enums,
// the options, the spectrum against the chain): InputError("--resume") naming what is wrong.
void read_header(CheckpointReader& r, LoadedCheckpoint& out);

// A resumed run's impact list: times and speeds as long as each other, at most `max_impacts`,
// finite, the times ascending from t_1 = 0.
void check_impacts(const CheckpointReader& r, const std::vector<double>& times,
                   const std::vector<double>& speeds, std::size_t max_impacts);

}  // namespace restitution::engine

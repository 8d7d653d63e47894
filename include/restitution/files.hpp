#pragma once
// The files the tool reads and writes, one rule for all of them.
//
// Reading: an input is a regular file (a FIFO, a device or a directory is refused before a byte
// is read: /dev/zero, a FIFO with no writer), read whole with a size limit; JSON is parsed with a
// nesting limit, so that no later dump() or destructor recurses deeper than the parser did.
// Every file read through here is noted as an input of this process.
//
// Writing: the output-safety rule. A target is never a non-regular file (a FIFO, a device, a
// directory), never a file this process read as an input, and, unless the caller passes force,
// either new or an artefact of the same kind (a checkpoint, a store: `same_kind`). The bytes go
// to a new temporary file beside the target, every write, the flush, fsync and close are
// checked, and only then is the temporary renamed over the target: the target is the old file
// or the whole new one, never a part.
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <string_view>

#include "restitution/errors.hpp"

namespace restitution::files {

// A file could not be written (a full disk, a write error, a closed descriptor): names the option that
// named it (or "stdout"). An InputError, so the CLI prints one line and exits with 2.
class OutputError : public InputError {
 public:
  using InputError::InputError;
};

// Size limits of what is read whole into memory.
inline constexpr std::uintmax_t spec_limit = std::uintmax_t{64} << 20;    // sweep specs
inline constexpr std::uintmax_t claims_limit = std::uintmax_t{64} << 20;  // reproduce --rejudge
// The deepest JSON nesting accepted anywhere (a chain file needs 2, a result 4).
inline constexpr int json_depth_limit = 64;

// `text` printable in one line: control characters escaped (\x0a), at most 200 characters.
std::string printable(std::string_view text);
// The same of a path.
std::string shown(const std::filesystem::path& path);

// The whole of a regular file of at most `limit` bytes; InputError naming `field` otherwise.
// Notes the file as an input (is_input()).
std::string read_input(const std::filesystem::path& path, const std::string& field,
                       std::uintmax_t limit);
// For files opened by a library of their own (SQLite stores): `path` must be a regular file
// (must_exist) or absent; InputError naming `field` otherwise. Notes it as an input when present.
void require_regular(const std::filesystem::path& path, const std::string& field, bool must_exist);
// Notes a file as an input of this process (no-op when it does not exist).
void note_input(const std::filesystem::path& path);
// Whether `path` is (the same inode as) a file noted as an input.
bool is_input(const std::filesystem::path& path);
// Lets check_output() replace this existing regular file without force, for the rest of the
// process (never when it is an input): a command's --force for a file that a library writes later
// (a checkpoint is written first minutes into a run, and must not be removed before then).
void allow_replace(const std::filesystem::path& path);
// Whether two paths name the same existing file.
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

// JSON with at most json_depth_limit levels of nesting; InputError naming `field`
// ("not valid JSON: ...", "nested deeper than 64 levels").
nlohmann::json parse_json(std::string_view text, const std::string& field);

// What may be replaced at a target path.
struct OutputRule {
  std::string field;   // the option that named the file ("--output", "--checkpoint")
  std::string kind;    // what the file is, for messages ("CSV file", "checkpoint")
  bool force = false;  // replace an existing regular file of any kind (never an input)
  // An existing file of the same kind (a checkpoint, a store) may be replaced without force.
  std::function<bool(const std::filesystem::path&)> same_kind;
};
// Throws InputError(rule.field) when the rule forbids writing `path` (its directory missing,
// a directory, a non-regular file, an input, an existing file of another kind without force).
void check_output(const std::filesystem::path& path, const OutputRule& rule);

// A file written whole or not at all (see the header comment). commit() checks and renames;
// without it (an exception, an early return) the temporary file is removed.
class AtomicFile {
 public:
  AtomicFile(const std::filesystem::path& path, OutputRule rule);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::ostream& out();
  void write(std::string_view bytes) { out().write(bytes.data(), std::streamsize(bytes.size())); }
  // Flush, fsync, close (each checked: OutputError naming the field), then rename over the target.
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Stream;
  std::filesystem::path path_, temporary_;
  OutputRule rule_;
  std::unique_ptr<Stream> stream_;
};

// A file that grows as a run goes (a scan's rows, flushed after each, so that a killed run keeps
// them): the same rule for the target, opened in place; flush() and close() check that every
// byte so far reached the file (OutputError naming the field otherwise).
class StreamFile {
 public:
  StreamFile(const std::filesystem::path& path, OutputRule rule);
  ~StreamFile();
  StreamFile(const StreamFile&) = delete;
  StreamFile& operator=(const StreamFile&) = delete;
  std::ostream& out();
  void flush();
  void close();
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Stream;
  std::filesystem::path path_;
  OutputRule rule_;
  std::unique_ptr<Stream> stream_;
  [[noreturn]] void fail(const std::string& what, int error);
};

// The whole of `text` to `path` through an AtomicFile.
void write_file(const std::filesystem::path& path, std::string_view text, const OutputRule& rule);

// Flushes stdout: OutputError("stdout") when anything written to it was lost (a full device, a
// closed descriptor; a pipe closed by its reader ends the process by SIGPIPE, as for any tool).
void flush_stdout();

// fsync of the directory holding `path`, so that a rename into it is durable.
void sync_directory(const std::filesystem::path& path);

// A unique new file beside `path` (".<name>.<random>.tmp", mode 0666 less the umask), opened for
// writing: its descriptor, and its path in `temporary`. InputError naming `field` when the
// directory refuses it.
int create_temporary(const std::filesystem::path& path, const std::string& field,
                     std::filesystem::path& temporary);

}  // namespace restitution::files

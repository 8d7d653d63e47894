#include "restitution/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ext/stdio_filebuf.h>
#include <mutex>
#include <random>
#include <set>
#include <tuple>
#include <utility>

namespace restitution::files {
namespace {

// A file by its device, inode and birth time: the inode alone would match a later file that
// reuses the number of a deleted input (a long-lived Python process reads many files), and the change
// time would let an input that the run itself writes (a store) drop out. Where the file system
// keeps no birth time, the inode alone.
using FileKey = std::tuple<dev_t, ino_t, long long, long long>;
FileKey key_of(const struct stat& info, int dir, const char* path, int flags) {
  struct statx x {};
  long long sec = 0, nsec = 0;
  if (::statx(dir, path, flags, STATX_BTIME, &x) == 0 && (x.stx_mask & STATX_BTIME) != 0) {
    sec = x.stx_btime.tv_sec;
    nsec = x.stx_btime.tv_nsec;
  }
  return {info.st_dev, info.st_ino, sec, nsec};
}
FileKey key_of(const struct stat& info, const std::filesystem::path& path) {
  return key_of(info, AT_FDCWD, path.c_str(), 0);
}
FileKey key_of(const struct stat& info, int fd) {
  return key_of(info, fd, "", AT_EMPTY_PATH);
}

std::mutex inputs_mutex;
std::set<FileKey>& inputs() {
  static std::set<FileKey> noted;
  return noted;
}
std::set<FileKey>& replaceable() {  // allow_replace()'s files (under inputs_mutex)
  static std::set<FileKey> allowed;
  return allowed;
}

void note(const FileKey& key) {
  const std::lock_guard<std::mutex> lock(inputs_mutex);
  inputs().insert(key);
}

std::string errno_text(int error) {
  return std::strerror(error);
}

std::string size_text(std::uintmax_t bytes) {
  if (bytes >= (std::uintmax_t{1} << 20)) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

std::string type_text(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::string shown(const std::filesystem::path& path) {
  return printable(path.string());
}

std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text.substr(0, 200)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\x%02x", u);
      out += escape;
    } else {
      out += c;
    }
  }
  if (text.size() > 200) out += "...";
  return out;
}

std::string read_input(const std::filesystem::path& path, const std::string& field,
                       std::uintmax_t limit) {
  // O_NONBLOCK: opening a FIFO with no writer must not wait for one; what is not a regular file
  // is refused from fstat before anything is read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(field, "cannot read " + shown(path) + ": " + errno_text(errno));
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } close{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) throw InputError(field, "cannot read " + shown(path));
  if (!S_ISREG(info.st_mode))
    throw InputError(field, shown(path) + " is " + type_text(info.st_mode) + ", not a file");
  const auto size = static_cast<std::uintmax_t>(info.st_size);
  if (size > limit)
    throw InputError(field, shown(path) + " holds " + size_text(size) + ", more than the " +
                                size_text(limit) + " this file may have");
  note(key_of(info, fd));
  std::string text(static_cast<std::size_t>(size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t r = ::read(fd, text.data() + got, text.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw InputError(field, "cannot read " + shown(path) + ": " + errno_text(errno));
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  text.resize(got);  // a file that shrank while read: what it held
  return text;
}

void require_regular(const std::filesystem::path& path, const std::string& field, bool must_exist) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    if (errno == ENOENT && !must_exist) return;
    throw InputError(field, "cannot open " + shown(path) + ": " + errno_text(errno));
  }
  if (!S_ISREG(info.st_mode))
    throw InputError(field, shown(path) + " is " + type_text(info.st_mode) + ", not a file");
  note(key_of(info, path));
}

void note_input(const std::filesystem::path& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0) note(key_of(info, path));
}

bool is_input(const std::filesystem::path& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return false;
  const std::lock_guard<std::mutex> lock(inputs_mutex);
  return inputs().count(key_of(info, path)) > 0;
}

void allow_replace(const std::filesystem::path& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) return;
  const std::lock_guard<std::mutex> lock(inputs_mutex);
  replaceable().insert(key_of(info, path));
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  struct stat x {
  }, y{};
  return ::stat(a.c_str(), &x) == 0 && ::stat(b.c_str(), &y) == 0 && x.st_dev == y.st_dev &&
         x.st_ino == y.st_ino;
}

nlohmann::json parse_json(std::string_view text, const std::string& field) {
  const nlohmann::json::parser_callback_t limit = [&](int depth, nlohmann::json::parse_event_t,
                                                      nlohmann::json&) {
    if (depth > json_depth_limit) {
      throw InputError(field, "nested deeper than " + std::to_string(json_depth_limit) + " levels");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, limit);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range (1e999)
    std::string what = e.what();
    const auto tag = what.find("] ");  // drop nlohmann's "[json.exception.parse_error.101] "
    what = tag == std::string::npos ? what : what.substr(tag + 2);
    if (what.size() > 160) what = what.substr(0, 160) + "...";
    throw InputError(field, "not valid JSON: " + what);
  }
}

void check_output(const std::filesystem::path& path, const OutputRule& rule) {
  if (path.empty()) throw InputError(rule.field, "an empty path");
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    if (errno != ENOENT)
      throw InputError(rule.field, "cannot write " + shown(path) + ": " + errno_text(errno));
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
    struct stat d {};
    if (::stat(dir.c_str(), &d) != 0 || !S_ISDIR(d.st_mode))
      throw InputError(rule.field, "cannot write " + shown(path) + ": its directory " + shown(dir) +
                                       " does not exist");
    return;
  }
  if (!S_ISREG(info.st_mode))
    throw InputError(rule.field, shown(path) + " is " + type_text(info.st_mode) +
                                     "; restitution writes only regular files");
  {
    const std::lock_guard<std::mutex> lock(inputs_mutex);
    const FileKey key = key_of(info, path);
    if (inputs().count(key) > 0)
      throw InputError(rule.field, shown(path) + " is an input of this run; it is never replaced");
    if (replaceable().count(key) > 0) return;
  }
  if (rule.same_kind && rule.same_kind(path)) return;
  if (rule.force) return;
  throw InputError(rule.field, shown(path) + " exists" +
                                   (rule.same_kind ? " and is not a " + rule.kind : "") +
                                   "; add --force to replace it");
}

int create_temporary(const std::filesystem::path& path, const std::string& field,
                     std::filesystem::path& temporary) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  static std::atomic<unsigned long> counter{0};
  std::random_device entropy;
  for (int attempt = 0; attempt < 100; ++attempt) {
    // (Appended piece by piece: gcc 12 warns falsely (-Wrestrict) on the chained operator+.)
    std::string name(1, '.');
    name += path.filename().string();
    name += '.';
    name += std::to_string(::getpid());
    name += '-';
    name += std::to_string(counter++);
    name += '-';
    name += std::to_string(entropy() % 100000);
    name += ".tmp";
    temporary = dir / name;
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST)
      throw InputError(field, "cannot write in " + shown(dir) + ": " + errno_text(errno));
  }
  throw InputError(field, "cannot create a temporary file in " + shown(dir));
}

void sync_directory(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

struct AtomicFile::Stream {
  int fd;
  __gnu_cxx::stdio_filebuf<char> buffer;
  std::ostream out;
  explicit Stream(int descriptor)
      : fd(descriptor), buffer(descriptor, std::ios::out, 1 << 16), out(&buffer) {}
};

AtomicFile::AtomicFile(const std::filesystem::path& path, OutputRule rule)
    : path_(path), rule_(std::move(rule)) {
  check_output(path_, rule_);
  const int fd = create_temporary(path_, rule_.field, temporary_);
  // A replaced file keeps its permissions (an export kept private stays private).
  struct stat old {};
  if (::stat(path_.c_str(), &old) == 0) ::fchmod(fd, old.st_mode & 07777);
  stream_ = std::make_unique<Stream>(fd);
}

AtomicFile::~AtomicFile() {
  if (stream_) {
    stream_.reset();  // closes the descriptor
    ::unlink(temporary_.c_str());
  }
}

std::ostream& AtomicFile::out() {
  return stream_->out;
}

void AtomicFile::commit() {
  const auto fail = [&](const std::string& what, int error) {
    stream_.reset();
    ::unlink(temporary_.c_str());
    throw OutputError(rule_.field, "cannot write " + shown(path_) + ": " + what +
                                       (error != 0 ? ": " + errno_text(error) : ""));
  };
  errno = 0;
  stream_->out.flush();
  if (!stream_->out) fail("a write failed", errno);
  if (::fsync(stream_->fd) != 0) fail("fsync failed", errno);
  // The filebuf owns the descriptor: close it through the filebuf and check.
  if (stream_->buffer.close() == nullptr) fail("close failed", errno);
  stream_.reset();
  // The target again, now: it may have been replaced by something else while this was written.
  try {
    check_output(path_, rule_);
  } catch (...) {
    ::unlink(temporary_.c_str());
    throw;
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw OutputError(rule_.field, "cannot replace " + shown(path_) + ": " + errno_text(error));
  }
  sync_directory(path_);
}

struct StreamFile::Stream {
  __gnu_cxx::stdio_filebuf<char> buffer;
  std::ostream out;
  explicit Stream(int descriptor) : buffer(descriptor, std::ios::out, 1 << 16), out(&buffer) {}
};

StreamFile::StreamFile(const std::filesystem::path& path, OutputRule rule)
    : path_(path), rule_(std::move(rule)) {
  check_output(path_, rule_);
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0)
    throw OutputError(rule_.field, "cannot write " + shown(path_) + ": " + errno_text(errno));
  stream_ = std::make_unique<Stream>(fd);
}

StreamFile::~StreamFile() = default;

std::ostream& StreamFile::out() {
  return stream_->out;
}

void StreamFile::fail(const std::string& what, int error) {
  stream_.reset();
  throw OutputError(rule_.field, "cannot write " + shown(path_) + ": " + what +
                                     (error != 0 ? ": " + errno_text(error) : ""));
}

void StreamFile::flush() {
  if (!stream_) return;
  errno = 0;
  stream_->out.flush();
  if (!stream_->out) fail("a write failed", errno);
}

void StreamFile::close() {
  if (!stream_) return;
  flush();
  errno = 0;
  if (stream_->buffer.close() == nullptr) fail("close failed", errno);
  stream_.reset();
}

void write_file(const std::filesystem::path& path, std::string_view text, const OutputRule& rule) {
  AtomicFile file(path, rule);
  file.write(text);
  file.commit();
}

void flush_stdout() {
  errno = 0;
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    const int error = errno;
    std::clearerr(stdout);
    throw OutputError("stdout", std::string("cannot write the output") +
                                    (error != 0 ? ": " + errno_text(error) : ""));
  }
}

}  // namespace restitution::files

#include "restitution/checkpoint.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "engine/checkpoint_io.hpp"
#include "engine/hard_wall_run.hpp"
#include "engine/soft_wall_engine.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"

namespace restitution {

CheckpointInfo read_checkpoint(const std::filesystem::path& file) {
  engine::CheckpointReader reader(file);
  engine::LoadedCheckpoint loaded;
  engine::read_header(reader, loaded);
  CheckpointInfo info;
  info.solver = loaded.solver;
  info.version = loaded.version;
  info.isa = loaded.isa;
  info.spectrum_solver = loaded.spectrum.solver;
  // The solver's options section: each solver reads and checks its own.
  if (loaded.solver == engine::hard_wall_solver) {
    const HardWallOptions o = engine::read_hard_wall_options(reader, loaded);
    info.velocity = o.velocity;
    info.precision = o.precision;
    info.reference = o.reference;
    info.engine = o.engine;
    info.max_impacts = o.max_impacts;
  } else if (loaded.solver == engine::soft_wall_solver) {
    const SoftWallOptions o = engine::read_soft_wall_options(reader, loaded);
    info.velocity = o.velocity;
    info.zeta = o.zeta;
    info.max_impacts = o.max_impacts;
  } else {
    engine::unknown_solver(reader, loaded.solver);
  }
  info.chain = std::move(loaded.chain);
  return info;
}

namespace {

std::filesystem::path lock_path(const std::filesystem::path& checkpoint) {
  // (Appended, not "." + name: GCC 12 warns falsely on the operator+ form, -Wrestrict.)
  std::string name = ".";
  name += checkpoint.filename().string();
  name += ".restitution-lock";
  return (checkpoint.has_parent_path() ? checkpoint.parent_path() : std::filesystem::path(".")) /
         name;
}

[[noreturn]] void lock_failed(const std::filesystem::path& lock, const std::string& why) {
  throw InputError("--checkpoint", "cannot lock " + files::shown(lock) + ": " + why);
}

// The locks this thread holds: a run inside the CLI's command shares the command's.
struct Held {
  unsigned long long device, inode;
  int fd;
  int count;
};
thread_local std::vector<Held> held_here;

Held* find_held(unsigned long long device, unsigned long long inode) {
  for (Held& h : held_here)
    if (h.device == device && h.inode == inode) return &h;
  return nullptr;
}

}  // namespace

CheckpointLock::CheckpointLock(const std::filesystem::path& checkpoint)
    : path_(lock_path(checkpoint)) {
  // The holder before this run may remove the file between the open here and the flock: the
  // lock is then on a file no other run can find, so it is taken again on the one at the path.
  for (int attempt = 0; attempt < 64; ++attempt) {
    // O_NOFOLLOW and O_NONBLOCK: never through a link, never waiting on a FIFO.
    engine::FileDescriptor fd(
        ::open(path_.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0666));
    if (!fd.open()) lock_failed(path_, std::strerror(errno));
    struct stat info {};
    if (::fstat(fd.get(), &info) != 0) lock_failed(path_, std::strerror(errno));
    // Only an empty regular file is a lock (and only such a one is removed afterwards).
    if (!S_ISREG(info.st_mode) || info.st_size != 0)
      lock_failed(path_, "it exists and is not a restitution lock file");
    device_ = info.st_dev;
    inode_ = info.st_ino;
    if (Held* h = find_held(device_, inode_)) {
      ++h->count;
      return;
    }
    if (::flock(fd.get(), LOCK_EX | LOCK_NB) != 0) {
      if (errno == EINTR) continue;
      if (errno == EWOULDBLOCK)
        throw InputError("--checkpoint",
                         files::shown(checkpoint) + " is being written by another run");
      lock_failed(path_, std::strerror(errno));
    }
    struct stat now {};
    if (::lstat(path_.c_str(), &now) == 0 && now.st_dev == info.st_dev &&
        now.st_ino == info.st_ino) {
      held_here.push_back({device_, inode_, fd.release(), 1});
      return;
    }
  }
  lock_failed(path_, "it keeps being replaced");
}

CheckpointLock::~CheckpointLock() {
  Held* h = find_held(device_, inode_);
  if (h == nullptr || --h->count > 0) return;
  // Removed while still locked: a run that opened it just now finds it gone after its flock.
  ::unlink(path_.c_str());
  ::close(h->fd);
  held_here.erase(held_here.begin() + (h - held_here.data()));
}

bool CheckpointLock::held(const std::filesystem::path& checkpoint) {
  const std::filesystem::path path = lock_path(checkpoint);
  engine::FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
  if (!fd.open()) return false;  // no lock file: no run holds it
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0 || !S_ISREG(info.st_mode)) return false;
  if (find_held(info.st_dev, info.st_ino) != nullptr) return false;  // this thread's own
  if (::flock(fd.get(), LOCK_EX | LOCK_NB) == 0) return false;       // released with fd
  return errno == EWOULDBLOCK;
}

void check_checkpoint_target(const std::filesystem::path& file, bool force,
                             const std::vector<std::filesystem::path>& inputs) {
  for (const std::filesystem::path& input : inputs) {
    if (!input.empty() && files::same_file(file, input))
      throw InputError("--checkpoint",
                       files::shown(file) + " is an input of this run; it is never replaced");
  }
  files::check_output(
      file, {"--checkpoint", "restitution checkpoint", force, engine::is_checkpoint_or_empty});
  check_checkpoint_free(file);
}

void check_checkpoint_free(const std::filesystem::path& file) {
  if (CheckpointLock::held(file))
    throw InputError("--checkpoint", files::shown(file) + " is being written by another run");
}

void allow_replacing_checkpoint_target(const std::filesystem::path& file) {
  files::allow_replace(file);
}

}  // namespace restitution

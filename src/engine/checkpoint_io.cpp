#include "engine/checkpoint_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>

#include "restitution/errors.hpp"
#include "restitution/version.hpp"

namespace restitution::engine {
namespace {

// Field lists shared by writing and reading (Io: CheckpointWriter or CheckpointReader).
template <class Io, class C>
void transfer_chain(Io& io, C& chain) {
  io.transfer(chain.masses);
  io.transfer(chain.springs);
  io.transfer(chain.spacing);
  io.transfer(chain.name);
}
template <class Io, class S>
void transfer_spectrum(Io& io, S& s) {
  io.transfer(s.omega);
  io.transfer(s.g);
  io.transfer(s.solver);
  io.transfer(s.completeness_error);
  io.transfer(s.long_double_weights);
  io.transfer(s.twisted_weights);
}

std::uint64_t fnv1a(const unsigned char* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

void write_all(int fd, const unsigned char* p, std::size_t n, const std::string& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0)
      throw std::runtime_error("checkpoint: cannot write " + path + ": " + std::strerror(errno));
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

}  // namespace

void CheckpointWriter::append(const void* data, std::size_t size) {
  const std::size_t at = bytes_.size();
  bytes_.resize(at + size);
  if (size > 0) std::memcpy(bytes_.data() + at, data, size);
}

CheckpointWriter::CheckpointWriter() {
  append(checkpoint_magic, sizeof checkpoint_magic);
  put(checkpoint_format);
}

void CheckpointWriter::put(const std::string& text) {
  put(static_cast<std::uint64_t>(text.size()));
  append(text.data(), text.size());
}

void CheckpointWriter::put(const Chain& chain) {
  transfer_chain(*this, chain);
}

void CheckpointWriter::put(const Spectrum& s) {
  transfer_spectrum(*this, s);
}

void CheckpointWriter::commit(const std::filesystem::path& path) {
  const std::uint64_t sum = fnv1a(bytes_.data(), bytes_.size());
  const std::string target = path.string();
  // One name: a kill -9 in the middle of a write leaves it behind, and the next write replaces
  // it (two processes checkpointing to one file is a mistake in any case).
  const std::string temporary = target + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError("--checkpoint", "cannot write " + temporary + ": " + std::strerror(errno));
  try {
    write_all(fd, bytes_.data(), bytes_.size(), temporary);
    write_all(fd, reinterpret_cast<const unsigned char*>(&sum), sizeof sum, temporary);
    if (::fsync(fd) != 0) throw std::runtime_error("checkpoint: fsync failed on " + temporary);
  } catch (...) {
    ::close(fd);
    ::unlink(temporary.c_str());
    throw;
  }
  ::close(fd);
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    ::unlink(temporary.c_str());
    throw InputError("--checkpoint", "cannot replace " + target + ": " + std::strerror(errno));
  }
  // The rename itself is durable only once the directory is.
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

CheckpointReader::CheckpointReader(const std::filesystem::path& path) : source_(path.string()) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError("--resume", "cannot read " + source_ + ": " + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    throw InputError("--resume", source_ + " is not a regular file");
  }
  bytes_.resize(static_cast<std::size_t>(info.st_size));
  std::size_t got = 0;
  while (got < bytes_.size()) {
    const ssize_t r = ::read(fd, bytes_.data() + got, bytes_.size() - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += static_cast<std::size_t>(r);
  }
  ::close(fd);
  if (got != bytes_.size() || bytes_.size() < sizeof checkpoint_magic + 12 ||
      std::memcmp(bytes_.data(), checkpoint_magic, sizeof checkpoint_magic) != 0) {
    throw InputError("--resume", source_ + " is not a restitution checkpoint");
  }
  std::uint64_t sum = 0;
  std::memcpy(&sum, bytes_.data() + bytes_.size() - sizeof sum, sizeof sum);
  bytes_.resize(bytes_.size() - sizeof sum);
  if (fnv1a(bytes_.data(), bytes_.size()) != sum) corrupt();
  at_ = sizeof checkpoint_magic;
  if (get<std::uint32_t>() != checkpoint_format) {
    throw InputError("--resume", source_ + " was written by another version of the format");
  }
}

void CheckpointReader::take(void* out, std::size_t size) {
  if (size > bytes_.size() - at_) corrupt();
  if (size > 0) std::memcpy(out, bytes_.data() + at_, size);  // an empty array's data() may be null
  at_ += size;
}

void CheckpointReader::corrupt() const {
  throw InputError("--resume", source_ + " is damaged (its checksum or length does not match)");
}

void CheckpointReader::get(std::string& text) {
  std::uint64_t size = 0;
  get(size);
  if (size > bytes_.size() - at_) corrupt();
  text.assign(reinterpret_cast<const char*>(bytes_.data() + at_), static_cast<std::size_t>(size));
  at_ += static_cast<std::size_t>(size);
}

void CheckpointReader::get(Chain& chain) {
  transfer_chain(*this, chain);
}

void CheckpointReader::get(Spectrum& s) {
  transfer_spectrum(*this, s);
}

namespace {

// The options a checkpoint keeps, for writing and reading alike.
template <class Io, class Hard, class Soft>
void transfer_options(Io& io, Hard& o, Soft& s) {
  io.transfer(o.velocity);
  io.transfer(o.max_impacts);
  io.transfer(o.max_passes);
  io.transfer(o.precision);
  io.transfer(o.reference);
  io.transfer(o.engine);
  io.transfer(o.extended_modes);
  io.transfer(o.checkpoint_every);
  io.transfer(s.zeta);
  io.transfer(s.velocity);
  io.transfer(s.max_impacts);
  io.transfer(s.max_passes);
}

}  // namespace

void write_header(CheckpointWriter& w, const CheckpointHeader& h) {
  w.put(h.solver);
  w.put(std::string(version));
  w.put(std::string(instruction_set()));
  w.put(*h.chain);
  w.put(*h.spectrum);
  w.put(h.scaling);
  transfer_options(w, h.hard, h.soft);
}

void read_header(CheckpointReader& r, LoadedCheckpoint& out) {
  CheckpointHeader& h = out.header;
  r.get(h.solver);
  r.get(out.version);
  r.get(out.isa);
  r.get(out.chain);
  r.get(out.spectrum);
  h.chain = &out.chain;
  h.spectrum = &out.spectrum;
  r.get(h.scaling);
  transfer_options(r, h.hard, h.soft);
  if (h.solver != "hard" && h.solver != "soft")
    throw InputError("--resume", "the checkpoint names an unknown solver '" + h.solver + "'");
  validate(out.chain);
  if (out.spectrum.size() != out.chain.size())
    throw InputError("--resume", "the checkpoint's spectrum does not match its chain");
}

}  // namespace restitution::engine

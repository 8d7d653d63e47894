#include "engine/checkpoint_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "restitution/errors.hpp"
#include "restitution/files.hpp"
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

constexpr std::uint64_t fnv_basis = 0xcbf29ce484222325ULL;
constexpr std::size_t io_block = std::size_t{1} << 22;

std::uint64_t fnv1a(std::uint64_t h, const unsigned char* p, std::size_t n) {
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
      throw files::OutputError("--checkpoint",
                               "cannot write " + path + ": " + std::strerror(errno));
    p += w;
    n -= static_cast<std::size_t>(w);
  }
}

// Reads up to n bytes (fewer only at the end of the file).
std::size_t read_some(int fd, unsigned char* p, std::size_t n) {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::read(fd, p + got, n - got);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    got += static_cast<std::size_t>(r);
  }
  return got;
}

}  // namespace

FileDescriptor::~FileDescriptor() {
  close();
}

void FileDescriptor::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool is_checkpoint_or_empty(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  char magic[sizeof checkpoint_magic] = {};
  struct stat info {};
  const bool regular = ::fstat(fd, &info) == 0 && S_ISREG(info.st_mode);
  const std::size_t got =
      regular ? read_some(fd, reinterpret_cast<unsigned char*>(magic), sizeof magic) : 0;
  ::close(fd);
  return regular &&
         (info.st_size == 0 ||
          (got == sizeof magic && std::memcmp(magic, checkpoint_magic, sizeof magic) == 0));
}

namespace {

files::OutputRule checkpoint_rule() {
  return {"--checkpoint", "restitution checkpoint", false, is_checkpoint_or_empty};
}

}  // namespace

CheckpointWriter::CheckpointWriter(const std::filesystem::path& path)
    : target_(path.string()), sum_(fnv_basis) {
  // The output-safety rule (files.hpp): a checkpoint replaces only a checkpoint (or an empty
  // file), never an input of the run or a non-regular file; the temporary is a new file of its
  // own, so that nothing beside the target is truncated either.
  files::check_output(path, checkpoint_rule());
  // One temporary name per target, so that a run killed in the middle of a write leaves one
  // file behind, which the next write replaces; it is replaced only when it is such a leftover
  // (a checkpoint's beginning, or empty), never a file of the user's.
  std::string name(1, '.');  // (appended: gcc 12 warns falsely, -Wrestrict, on "." + string)
  name += path.filename().string();
  name += ".restitution-tmp";
  const std::filesystem::path temporary =
      (path.has_parent_path() ? path.parent_path() : std::filesystem::path(".")) / name;
  temporary_ = temporary.string();
  files::check_output(temporary, {"--checkpoint", "restitution checkpoint's leftover", false,
                                  is_checkpoint_or_empty});
  // O_NOFOLLOW: a leftover that is a link to some other file is refused, not written through.
  fd_ = FileDescriptor(
      ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0666));
  if (!fd_.open())
    throw InputError("--checkpoint", "cannot write " + temporary_ + ": " + std::strerror(errno));
  // Grown as written, up to io_block: a small checkpoint touches few pages.
  buffer_.reserve(std::size_t{1} << 16);
  append(checkpoint_magic, sizeof checkpoint_magic);
  put(checkpoint_format);
}

CheckpointWriter::~CheckpointWriter() {
  if (fd_.open()) {
    fd_.close();
    ::unlink(temporary_.c_str());
  }
}

void CheckpointWriter::flush() {
  sum_ = fnv1a(sum_, buffer_.data(), buffer_.size());
  write_all(fd_.get(), buffer_.data(), buffer_.size(), temporary_);
  buffer_.clear();
}

void CheckpointWriter::append(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  while (size > 0) {
    const std::size_t take = std::min(size, io_block - buffer_.size());
    buffer_.insert(buffer_.end(), p, p + take);
    p += take;
    size -= take;
    if (buffer_.size() == io_block) flush();
  }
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

void CheckpointWriter::commit() {
  flush();
  const std::uint64_t sum = sum_;
  write_all(fd_.get(), reinterpret_cast<const unsigned char*>(&sum), sizeof sum, temporary_);
  if (::fsync(fd_.get()) != 0)
    throw files::OutputError("--checkpoint",
                             "fsync failed on " + temporary_ + ": " + std::strerror(errno));
  if (::close(fd_.release()) != 0) {
    ::unlink(temporary_.c_str());
    throw files::OutputError("--checkpoint",
                             "cannot write " + temporary_ + ": " + std::strerror(errno));
  }
  // The target again: it may have been replaced by something else since the last write.
  try {
    files::check_output(target_, checkpoint_rule());
  } catch (...) {
    ::unlink(temporary_.c_str());
    throw;
  }
  if (::rename(temporary_.c_str(), target_.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw files::OutputError("--checkpoint",
                             "cannot replace " + target_ + ": " + std::strerror(error));
  }
  // The rename itself is durable only once the directory is.
  files::sync_directory(target_);
}

CheckpointReader::CheckpointReader(const std::filesystem::path& path) : source_(path.string()) {
  fd_ = FileDescriptor(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (!fd_.open())
    throw InputError("--resume", "cannot read " + source_ + ": " + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd_.get(), &info) != 0 || !S_ISREG(info.st_mode)) {
    throw InputError("--resume", source_ + " is not a regular file");
  }
  const auto size = static_cast<std::size_t>(info.st_size);
  // No larger than the file: a small checkpoint touches few pages.
  buffer_.resize(std::clamp<std::size_t>(size, 1, io_block));
  // First pass: the magic and the checksum over everything before the last 8 bytes.
  char magic[sizeof checkpoint_magic] = {};
  std::uint64_t sum = fnv_basis, stored = 0;
  bool whole = size >= sizeof checkpoint_magic + 12;
  if (whole) {
    const std::size_t payload = size - sizeof stored;
    for (std::size_t done = 0; done < payload;) {
      const std::size_t want = std::min(buffer_.size(), payload - done);
      if (read_some(fd_.get(), buffer_.data(), want) != want) {
        whole = false;
        break;
      }
      if (done == 0) std::memcpy(magic, buffer_.data(), sizeof magic);
      sum = fnv1a(sum, buffer_.data(), want);
      done += want;
    }
    whole = whole && read_some(fd_.get(), reinterpret_cast<unsigned char*>(&stored),
                               sizeof stored) == sizeof stored;
  }
  if (!whole || std::memcmp(magic, checkpoint_magic, sizeof checkpoint_magic) != 0)
    throw InputError("--resume", source_ + " is not a restitution checkpoint");
  if (sum != stored) corrupt();
  // Second pass: the payload after the magic.
  if (::lseek(fd_.get(), static_cast<off_t>(sizeof checkpoint_magic), SEEK_SET) < 0)
    throw InputError("--resume", "cannot read " + source_ + ": " + std::strerror(errno));
  left_ = size - sizeof stored - sizeof checkpoint_magic;
  if (get<std::uint32_t>() != checkpoint_format)
    throw InputError("--resume", source_ + " was written by another version of the format");
}

void CheckpointReader::take(void* out, std::size_t size) {
  if (size > left_) corrupt();
  auto* p = static_cast<unsigned char*>(out);
  while (size > 0) {
    if (at_ == buffered_) {
      buffered_ = read_some(fd_.get(), buffer_.data(), std::min(buffer_.size(), left_));
      at_ = 0;
      if (buffered_ == 0) corrupt();  // the file shrank since the checksum's pass
    }
    const std::size_t n = std::min(size, buffered_ - at_);
    std::memcpy(p, buffer_.data() + at_, n);
    p += n;
    at_ += n;
    size -= n;
    left_ -= n;
  }
}

void CheckpointReader::corrupt() const {
  throw InputError("--resume",
                   files::shown(source_) + " is damaged (its checksum or length does not match)");
}

void CheckpointReader::invalid(const std::string& what) const {
  throw InputError("--resume", files::shown(source_) + ": " + what);
}

void CheckpointReader::get(std::string& text) {
  std::uint64_t size = 0;
  get(size);
  if (size > left_) corrupt();
  text.resize(static_cast<std::size_t>(size));
  take(text.data(), text.size());
}

void CheckpointReader::get(Chain& chain) {
  transfer_chain(*this, chain);
}

void CheckpointReader::get(Spectrum& s) {
  transfer_spectrum(*this, s);
}

void write_header(CheckpointWriter& w, const CheckpointHeader& h) {
  w.put(h.solver);
  w.put(std::string(version));
  w.put(std::string(instruction_set()));
  w.put(*h.chain);
  w.put(*h.spectrum);
  w.put(h.scaling);
  if (h.options != nullptr) h.options->save(w);
}

namespace {

// Valid UTF-8 (results print these strings as JSON); `plain`: no control characters either.
bool readable(const std::string& text, bool plain) {
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = p[i];
    if (c < 0x80) {
      if (plain && (c < 0x20 || c == 0x7f)) return false;
      ++i;
      continue;
    }
    const std::size_t extra = c >= 0xf0 ? 3 : c >= 0xe0 ? 2 : c >= 0xc2 ? 1 : 0;
    if (extra == 0 || c > 0xf4) return false;
    std::uint32_t code = c & (0x3fu >> extra);
    for (std::size_t k = 1; k <= extra; ++k) {
      if (i + k >= n || (p[i + k] & 0xc0) != 0x80) return false;
      code = (code << 6) | (p[i + k] & 0x3fu);
    }
    // Overlong forms, surrogates and beyond U+10FFFF.
    if ((extra == 2 && code < 0x800) || (extra == 3 && (code < 0x10000 || code > 0x10ffff)) ||
        (code >= 0xd800 && code <= 0xdfff))
      return false;
    i += extra + 1;
  }
  return true;
}

// Relative agreement of two sums of positive terms, to rounding over many terms.
bool agrees(long double a, long double b) {
  return std::abs(a - b) <= 1e-8L * std::max(std::abs(a), std::abs(b));
}

// The spectrum against its chain in O(n): the lengths, omega_1 = 0 <= omega_2 <= ..., g_j >= 0,
// and three identities of D = M^-1/2 K M^-1/2 that every omega_j or g_j enters:
//   sum_j omega_j^2 = trace D = sum_i (k_{i-1} + k_i) / m_i  (k_0 = k_n = 0),
//   sum_j g_j^2 = 1 (e_j orthonormal),  sum_j g_j^2 omega_j^2 = D_11 = k_1 / m_1.
// (A soft wall's checkpoint holds the free chain's spectrum too: its wall modes are recomputed.)
void check_spectrum(const CheckpointReader& r, const Chain& chain, const Spectrum& s) {
  const std::size_t n = chain.size();
  r.require_size(s.omega, n, "the spectrum's omega");
  r.require_size(s.g, n, "the spectrum's g");
  r.require(s.long_double_weights <= n && s.twisted_weights <= n,
            "the spectrum counts more special weights than it has modes");
  r.require_finite(s.completeness_error, "the spectrum's completeness error");
  r.require(readable(s.solver, true), "the spectrum's solver name is not plain text");
  r.require(s.omega[0] == 0.0, "the spectrum's first frequency (the c.m. mode) is not 0");
  long double trace = 0, sum_omega2 = 0, sum_g2 = 0, sum_g2_omega2 = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const double w = s.omega[j], g = s.g[j];
    if (j > 0)
      r.require(w >= s.omega[j - 1] && w > 0 && w < std::numeric_limits<double>::infinity(),
                "the spectrum's omega is not positive, finite and ascending");
    r.require(g >= 0 && g < std::numeric_limits<double>::infinity(),
              "the spectrum's g holds a negative or non-finite value");
    const long double left = j > 0 ? chain.springs[j - 1] : 0.0;
    const long double right = j + 1 < n ? chain.springs[j] : 0.0;
    trace += (left + right) / chain.masses[j];
    const long double w2 = static_cast<long double>(w) * w, g2 = static_cast<long double>(g) * g;
    sum_omega2 += w2;
    sum_g2 += g2;
    sum_g2_omega2 += g2 * w2;
  }
  r.require(agrees(sum_omega2, trace),
            "the spectrum does not belong to the chain (sum of omega_j^2 is not trace(M^-1 K))");
  r.require(agrees(sum_g2, 1.0L), "the spectrum's g is not normalised (sum of g_j^2 is not 1)");
  r.require(agrees(sum_g2_omega2, static_cast<long double>(chain.springs[0]) / chain.masses[0]),
            "the spectrum's g does not belong to the chain (sum of g_j^2 omega_j^2 is not "
            "k_1 / m_1)");
}

}  // namespace

void read_header(CheckpointReader& r, LoadedCheckpoint& out) {
  r.get(out.solver);
  r.get(out.version);
  r.get(out.isa);
  r.get(out.chain);
  r.get(out.spectrum);
  r.get(out.scaling);
  // Everything checked against everything else before any of it is used.
  r.require(readable(out.version, true) && readable(out.isa, true),
            "its version or instruction set is not plain text");
  r.require(readable(out.chain.name, false), "its chain's name is not valid UTF-8");
  try {
    validate(out.chain);
  } catch (const InputError& e) {
    r.invalid(std::string("its chain: ") + e.what());
  }
  check_spectrum(r, out.chain, out.spectrum);
}

void unknown_solver(const CheckpointReader& r, const std::string& solver) {
  r.invalid("names an unknown solver" +
            (readable(solver, true) ? " '" + solver + "'" : std::string()));
}

void require_solver(const CheckpointReader& r, const LoadedCheckpoint& c, std::string_view solver) {
  if (c.solver == solver) return;
  if (!readable(c.solver, true)) unknown_solver(r, c.solver);
  throw InputError("--resume", r.source() + " is a checkpoint of `" + c.solver + "`");
}

void check_scaling(const CheckpointReader& r, const LoadedCheckpoint& c, double velocity,
                   double zeta) {
  // The scaling is a function of the chain, the velocity and zeta.
  Scaling expected;
  try {
    expected = scaling_for(c.chain, velocity, zeta);
  } catch (const InputError& e) {
    r.invalid(e.what());
  }
  r.require(expected.spring_exp == c.scaling.spring_exp &&
                expected.mass_exp == c.scaling.mass_exp &&
                expected.velocity_exp == c.scaling.velocity_exp,
            "the stored scaling is not the one its chain and options give");
}

void require_end(const CheckpointReader& r) {
  if (!r.done()) r.invalid("the checkpoint has bytes left over");
}

void check_impacts(const CheckpointReader& r, const std::vector<double>& times,
                   const std::vector<double>& speeds, std::size_t max_impacts) {
  r.require(times.size() == speeds.size(), "the saved impact times and speeds differ in number");
  r.require(times.size() <= max_impacts, "the saved run has more impacts than its max_impacts");
  r.require_finite(speeds, "the saved impact speeds");
  r.require(times.empty() || times.front() == 0.0, "the saved first impact is not at t = 0");
  for (std::size_t p = 0; p < times.size(); ++p)
    r.require(std::isfinite(times[p]) && (p == 0 || times[p] >= times[p - 1]),
              "the saved impact times are not finite and ascending");
}

}  // namespace restitution::engine

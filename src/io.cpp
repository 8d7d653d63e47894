#include "restitution/io.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "restitution/errors.hpp"
#include "restitution/files.hpp"

namespace restitution {
namespace {

// A CSV file written through one buffer: numbers by std::to_chars, the shortest text that reads
// back to the same double (exact and small), in 1 MB writes. Provenance comments first. The file
// is whole or absent (files.hpp's AtomicFile: every write checked, then renamed into place): an
// existing file at the path is replaced, unless it is an input of the run or not a regular file.
class CsvFile {
 public:
  CsvFile(const std::filesystem::path& path, const std::string& comment)
      : out_(path, {"--out", "CSV file", true, nullptr}) {
    buffer_.reserve(chunk + 64);
    buffer_ += comment;
  }
  // The last rows, then the file into place; without it (an exception) nothing is left behind.
  void commit() {
    flush();
    out_.commit();
  }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;

  CsvFile& text(const std::string& s) {
    buffer_ += s;
    return *this;
  }
  CsvFile& character(char c) {
    buffer_ += c;
    return *this;
  }
  CsvFile& number(double x) {
    if (std::isnan(x)) return text("nan");
    char digits[32];
    const auto [end, ec] = std::to_chars(digits, digits + sizeof digits, x);
    buffer_.append(digits, end);
    return *this;
  }
  CsvFile& integer(std::size_t i) {
    char digits[24];
    const auto [end, ec] = std::to_chars(digits, digits + sizeof digits, i);
    buffer_.append(digits, end);
    return *this;
  }
  void end_row() {
    buffer_ += '\n';
    if (buffer_.size() >= chunk) flush();
  }

 private:
  static constexpr std::size_t chunk = 1 << 20;
  files::AtomicFile out_;
  std::string buffer_;

  void flush() {
    out_.write(buffer_);
    buffer_.clear();
  }
};

}  // namespace

void write_impacts_csv(const std::filesystem::path& path, const std::vector<double>& times,
                       const std::vector<double>& speeds, const Chain& chain, double velocity,
                       const std::string& comment) {
  CsvFile out(path, comment);
  const double time_scale = std::sqrt(chain.masses.front() / chain.springs.front());
  out.text("p,t_p[t0],dt_p[t0],v_p[a/t0],dt_p_star,v_p_star").end_row();
  for (std::size_t p = 0; p < times.size(); ++p) {
    const double dt = p + 1 < times.size() ? times[p + 1] - times[p] : NAN;
    out.integer(p + 1).character(',').number(times[p]).character(',').number(dt).character(',');
    out.number(speeds[p]).character(',').number(dt / time_scale).character(',');
    out.number(speeds[p] / velocity).end_row();
  }
  out.commit();
}

void write_mode_energies_csv(const std::filesystem::path& path, const ModeEnergyRecorder& rec,
                             const std::string& comment) {
  CsvFile out(path, comment);
  out.text("p");
  for (std::size_t j : rec.modes()) out.text(",E_").integer(j + 1).text("[m a^2/t0^2]");
  out.end_row();
  for (std::size_t p = 0; p < rec.energies().size(); ++p) {
    out.integer(p);
    for (double e : rec.energies()[p]) out.character(',').number(e);
    out.end_row();
  }
  out.commit();
}

void write_final_modes_csv(const std::filesystem::path& path, const FinalModeRecorder& rec,
                           const Spectrum& spectrum, const std::string& comment) {
  CsvFile out(path, comment);
  out.text("j,omega_j[1/t0],g_j,E_j[m a^2/t0^2]").end_row();
  for (std::size_t j = 0; j < rec.energies().size(); ++j) {
    out.integer(j + 1).character(',').number(rec.omega()[j]).character(',');
    out.number(spectrum.g[j]).character(',').number(rec.energies()[j]).end_row();
  }
  out.commit();
}

void write_trajectory_csv(const std::filesystem::path& path, const Trajectory& trajectory,
                          const std::string& comment) {
  CsvFile out(path, comment);
  out.text("t[t0]");
  const std::size_t n = trajectory.positions.empty() ? 0 : trajectory.positions.front().size();
  for (std::size_t i = 0; i < n; ++i) out.text(",x_").integer(i + 1).text("[a]");
  out.end_row();
  for (std::size_t s = 0; s < trajectory.times.size(); ++s) {
    out.number(trajectory.times[s]);
    for (double x : trajectory.positions[s]) out.character(',').number(x);
    out.end_row();
  }
  out.commit();
}

}  // namespace restitution

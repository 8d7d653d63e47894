#include "restitution/io.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "restitution/errors.hpp"

namespace restitution {
namespace {

// Shortest text that reads back to the same double (CSV files stay exact and small).
std::string exact(double x) {
  if (std::isnan(x)) return "nan";
  char buffer[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
    if (std::strtod(buffer, nullptr) == x) break;
  }
  return buffer;
}

std::ofstream open_csv(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw InputError("--out", "cannot write " + path.string());
  return out;
}

}  // namespace

void write_impacts_csv(const std::filesystem::path& path, const std::vector<double>& times,
                       const std::vector<double>& speeds, const Chain& chain, double velocity) {
  std::ofstream out = open_csv(path);
  const double time_scale = std::sqrt(chain.masses.front() / chain.springs.front());
  out << "p,t_p[t0],dt_p[t0],v_p[a/t0],dt_p_star,v_p_star\n";
  for (std::size_t p = 0; p < times.size(); ++p) {
    const double dt = p + 1 < times.size() ? times[p + 1] - times[p] : NAN;
    out << p + 1 << ',' << exact(times[p]) << ',' << exact(dt) << ',' << exact(speeds[p]) << ','
        << exact(dt / time_scale) << ',' << exact(speeds[p] / velocity) << '\n';
  }
}

void write_mode_energies_csv(const std::filesystem::path& path, const ModeEnergyRecorder& rec) {
  std::ofstream out = open_csv(path);
  out << "p";
  for (std::size_t j : rec.modes()) out << ",E_" << j + 1 << "[m a^2/t0^2]";
  out << '\n';
  for (std::size_t p = 0; p < rec.energies().size(); ++p) {
    out << p;
    for (double e : rec.energies()[p]) out << ',' << exact(e);
    out << '\n';
  }
}

void write_final_modes_csv(const std::filesystem::path& path, const FinalModeRecorder& rec,
                           const Spectrum& spectrum) {
  std::ofstream out = open_csv(path);
  out << "j,omega_j[1/t0],g_j,E_j[m a^2/t0^2]\n";
  for (std::size_t j = 0; j < rec.energies().size(); ++j) {
    out << j + 1 << ',' << exact(rec.omega()[j]) << ',' << exact(spectrum.g[j]) << ','
        << exact(rec.energies()[j]) << '\n';
  }
}

void write_trajectory_csv(const std::filesystem::path& path, const Trajectory& trajectory) {
  std::ofstream out = open_csv(path);
  out << "t[t0]";
  const std::size_t n = trajectory.positions.empty() ? 0 : trajectory.positions.front().size();
  for (std::size_t i = 0; i < n; ++i) out << ",x_" << i + 1 << "[a]";
  out << '\n';
  for (std::size_t s = 0; s < trajectory.times.size(); ++s) {
    out << exact(trajectory.times[s]);
    for (double x : trajectory.positions[s]) out << ',' << exact(x);
    out << '\n';
  }
}

}  // namespace restitution

#include "restitution/io.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "restitution/errors.hpp"

namespace restitution {
namespace {

std::vector<double> number_array(const nlohmann::json& doc, const char* field) {
  const nlohmann::json& value = doc.at(field);
  if (!value.is_array()) throw InputError(field, "must be an array of numbers");
  std::vector<double> out;
  out.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].is_number()) {
      throw InputError(std::string(field) + "[" + std::to_string(i) + "]",
                       "must be a number, got " + value[i].dump());
    }
    out.push_back(value[i].get<double>());
  }
  return out;
}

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

Chain chain_from_json(const std::string& text, const std::string& source) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    std::string what = e.what();
    const auto tag = what.find("] ");  // drop nlohmann's "[json.exception.parse_error.101] " tag
    throw InputError(source,
                     "malformed JSON: " + (tag == std::string::npos ? what : what.substr(tag + 2)));
  }
  if (!doc.is_object()) throw InputError(source, "must be a JSON object with a \"springs\" array");
  for (const auto& item : doc.items()) {
    if (item.key() != "springs" && item.key() != "masses" && item.key() != "spacing" &&
        item.key() != "name") {
      throw InputError(item.key(),
                       "unknown field in " + source + " (expected springs, masses, spacing, name)");
    }
  }
  if (!doc.contains("springs")) throw InputError("springs", "missing in " + source);
  Chain chain;
  chain.springs = number_array(doc, "springs");
  if (doc.contains("masses")) {
    chain.masses = number_array(doc, "masses");
    if (chain.masses.size() != chain.springs.size() + 1) {
      throw InputError("masses",
                       "has " + std::to_string(chain.masses.size()) + " entries, expected " +
                           std::to_string(chain.springs.size() + 1) + " (one more than springs)");
    }
  } else {
    chain.masses.assign(chain.springs.size() + 1, 1.0);
  }
  if (doc.contains("spacing")) {
    if (!doc["spacing"].is_number()) throw InputError("spacing", "must be a number");
    chain.spacing = doc["spacing"].get<double>();
  }
  chain.name =
      doc.contains("name") && doc["name"].is_string() ? doc["name"].get<std::string>() : source;
  validate(chain);
  return chain;
}

Chain chain_from_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("--chain", "cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return chain_from_json(text.str(), path.filename().string());
}

nlohmann::json to_json(const HardWallResult& r) {
  return {{"n", r.n},
          {"eta", r.eta},
          {"velocity_ratio", r.velocity_ratio},
          {"inelasticity", r.inelasticity},
          {"collisions", r.collisions},
          {"contact_time", r.contact_time},
          {"energy_error", r.energy_error},
          {"cm_velocity", r.cm_velocity},
          {"impulse", r.impulse},
          {"plateau_interval", r.plateau_interval},
          {"plateau_speed", r.plateau_speed},
          {"lambda", r.lambda},
          {"kappa", r.kappa},
          {"grazes", r.grazes},
          {"passes", r.passes},
          {"evaluations", r.evaluations},
          {"stop_reason", to_string(r.stop_reason)}};
}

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

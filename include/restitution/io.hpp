#pragma once
// Files in and out: chain files (JSON), records (CSV with units in the headers), results (JSON).
//
// Chain file:  {"springs": [k_1, ..., k_{n-1}], "masses": [m_1, ..., m_n], "spacing": a}
//              masses optional (default 1 each), spacing optional (default 1).
// CSV headers carry units in brackets, e.g. "t_p[t0]"; t0 is the time unit (a / v_c by default).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/observers.hpp"
#include "restitution/spectrum.hpp"

namespace restitution {

// Throws InputError naming the field ("chain file", "springs", "masses[2]", ...).
Chain chain_from_json(const std::string& text, const std::string& source = "chain file");
Chain chain_from_file(const std::filesystem::path& path);

nlohmann::json to_json(const HardWallResult& result);  // scalars only; impacts go to CSV

// impacts.csv: p, t_p, dt_p = t_{p+1} - t_p (nan for the last), v_p, and the paper's starred
// units dt_p* = dt_p / sqrt(m_1 / k_1), v_p* = v_p / v_c.
void write_impacts_csv(const std::filesystem::path& path, const std::vector<double>& times,
                       const std::vector<double>& speeds, const Chain& chain, double velocity);
// mode_energies.csv: p, then E_j for each recorded mode (1-based j in the header).
void write_mode_energies_csv(const std::filesystem::path& path, const ModeEnergyRecorder& recorder);
// final_modes.csv: j (1-based), omega_j, g_j, E_j^(f).
void write_final_modes_csv(const std::filesystem::path& path, const FinalModeRecorder& recorder,
                           const Spectrum& spectrum);
// trajectory.csv: t, x_1 .. x_n.
void write_trajectory_csv(const std::filesystem::path& path, const Trajectory& trajectory);

}  // namespace restitution

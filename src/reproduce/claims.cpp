#include "reproduce/claims.hpp"

#include <cmath>
#include <numeric>
#include <utility>

#include "restitution/errors.hpp"
#include "restitution/stats.hpp"

namespace restitution::reproduction {

void Claims::add(const std::string& id, const std::string& section, const std::string& claim,
                 json paper, json measured, const std::string& status, const std::string& rule,
                 const std::string& command, const std::string& note) {
  rows_.push_back({{"id", id},
                   {"section", section},
                   {"claim", claim},
                   {"paper", std::move(paper)},
                   {"measured", std::move(measured)},
                   {"status", status},
                   {"rule", rule},
                   {"command", command},
                   {"note", note}});
}

std::vector<double> log_space(double from, double to, std::size_t count) {
  std::vector<double> v(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double s = count > 1 ? static_cast<double>(i) / static_cast<double>(count - 1) : 0.0;
    v[i] = from * std::pow(to / from, s);
  }
  return v;
}

std::vector<std::size_t> log_sizes(std::size_t from, std::size_t to, std::size_t count) {
  std::vector<std::size_t> sizes;
  for (double x : log_space(static_cast<double>(from), static_cast<double>(to), count)) {
    const auto n = static_cast<std::size_t>(std::llround(x));
    if (sizes.empty() || sizes.back() != n) sizes.push_back(n);
  }
  return sizes;
}

std::string g6(double x) {
  return fmt::format("{:.6g}", x);
}

namespace {
std::vector<std::string> unfinished;  // (reproduce runs its stages on one thread)
Observer* observer = nullptr;
}  // namespace

Observer* run_observer() {
  return observer;
}
void set_run_observer(Observer* o) {
  observer = o;
}

void require_final(StopReason reason, const std::string& what) {
  if (reason == StopReason::interrupted) throw Interrupted("reproduce");
  if (!is_final(reason)) unfinished.push_back(what + ": " + to_string(reason));
}

std::vector<std::string> take_not_final() {
  return std::exchange(unfinished, {});
}

HardWallResult hard(const Chain& chain) {
  HardWallResult r = hard_wall(chain, spectrum(chain), {}, run_observer());
  require_final(r.stop_reason, "hard wall, " + chain.name);
  return r;
}

std::vector<double> intervals(const HardWallResult& r) {  // dt_p = t_{p+1} - t_p, p = 1..f-1
  std::vector<double> dt;
  for (std::size_t p = 1; p < r.impact_times.size(); ++p)
    dt.push_back(r.impact_times[p] - r.impact_times[p - 1]);
  return dt;
}

std::vector<std::size_t> all_modes(const Chain& c) {  // 0-based, c.m. mode first
  std::vector<std::size_t> modes(c.size());
  std::iota(modes.begin(), modes.end(), std::size_t{0});
  return modes;
}

// E_j^(p), p = 0..f, of recorded mode column j.
std::vector<double> mode_column(const ModeEnergyRecorder& rec, std::size_t j) {
  std::vector<double> v;
  for (const auto& row : rec.energies()) v.push_back(row[j]);
  return v;
}

json trajectory_json(const Trajectory& t) {
  return {{"t", t.times}, {"x", t.positions}};
}

}  // namespace restitution::reproduction

namespace restitution {

using reproduction::g6;
using reproduction::json;

std::string claims_markdown(const nlohmann::json& claims, bool quick, const std::string& partial) {
  auto cell = [](const json& v) {
    std::string s;
    if (v.is_number_float()) {
      s = g6(v.get<double>());
    } else if (v.is_string()) {
      s = v.get<std::string>();
    } else if (v.is_object()) {
      for (const auto& [key, value] : v.items()) {
        if (!s.empty()) s += ", ";
        s += key + " = " + (value.is_number_float() ? g6(value.get<double>()) : value.dump());
      }
    } else {
      s = v.dump();
    }
    std::string escaped;
    for (char ch : s) escaped += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return escaped;
  };
  std::string md = "# The paper's claims, measured again\n\n";
  md += fmt::format(
      "Made by `build/restitution reproduce{}`. Status: *agrees* / *disagrees* by the rule in "
      "each row, fixed before the measurement; *not checkable* where the paper gives nothing to "
      "compare. Units: m = a = v_c = 1.\n\n",
      quick ? " --quick" : "");
  int agree = 0, disagree = 0;
  for (const auto& row : claims) {
    agree += row["status"] == "agrees";
    disagree += row["status"] == "disagrees";
  }
  if (!partial.empty())
    md += "**Partial: " + partial + " stages done; the run was stopped or is still going.**\n\n";
  md += fmt::format("{} rows: {} agree, {} disagree.\n\n", claims.size(), agree, disagree);
  md += "| id | section | claim | paper | measured | status | rule | command | note |\n";
  md += "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : claims) {
    md += fmt::format("| {} | {} | {} | {} | {} | **{}** | {} | `{}` | {} |\n", cell(row["id"]),
                      cell(row["section"]), cell(row["claim"]), cell(row["paper"]),
                      cell(row["measured"]), cell(row["status"]), cell(row["rule"]),
                      cell(row["command"]), cell(row["note"]));
  }
  return md;
}

}  // namespace restitution

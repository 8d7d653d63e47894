#include "reproduce/claims.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "restitution/errors.hpp"
#include "restitution/stats.hpp"

namespace restitution::reproduction {

void Claims::add(Row row) {
  const std::string rule = describe(row.check) + (row.how.empty() ? "" : "; " + row.how);
  json alternatives = json::array();
  for (auto& [name, check] : row.alternatives)
    alternatives.push_back({{"name", name}, {"check", std::move(check)}});
  json out = {{"id", row.id},
              {"kind", row.derived ? "derived" : "paper"},
              {"section", row.section},
              {"claim", row.claim},
              {"paper", std::move(row.paper)},
              {"measured", std::move(row.measured)},
              {"rule", rule},
              {"check", std::move(row.check)},
              {"alternatives", std::move(alternatives)},
              {"command", row.command},
              {"note", row.note}};
  evaluate(out);
  rows_.push_back(std::move(out));
}

void evaluate(json& row) {
  const json& check = row["check"];
  const json& measured = row["measured"];
  row["status"] = judge(check, measured);
  row["margin"] = margin(check, measured);
  json sensitivity = json::object();
  if (!check.is_null()) {
    for (const auto& [name, factor] :
         {std::pair{"half tolerance", 0.5}, {"double tolerance", 2.0}}) {
      const json other = scaled(check, factor);
      if (other != check)
        sensitivity[name] = {{"rule", describe(other)}, {"status", judge(other, measured)}};
    }
  }
  if (row.contains("alternatives")) {
    if (!row["alternatives"].is_array())
      throw std::invalid_argument("alternatives is not an array");
    for (const json& alt : row["alternatives"]) {
      if (!alt.is_object() || !alt.contains("name") || !alt["name"].is_string() ||
          !alt.contains("check"))
        throw std::invalid_argument("an alternative without name and check");
      // margin() reads every part of the check (judge() stops at the first that decides) and
      // refuses a malformed one, which describe() assumes away.
      margin(alt["check"], measured);
      const std::string status = judge(alt["check"], measured);
      sensitivity[alt["name"].get<std::string>()] = {{"rule", describe(alt["check"])},
                                                     {"status", status}};
    }
  }
  row["sensitivity"] = std::move(sensitivity);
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

HardWallResult hard(const Chain& chain, std::initializer_list<Observer*> recorders,
                    const HardWallOptions& options) {
  ObserverList observers(recorders);
  observers.add(run_observer());
  HardWallResult r = hard_wall(chain, spectrum(chain), options, &observers);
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

Fronts fronts(const Trajectory& t, double v_c, double window) {
  Fronts f;
  const std::size_t samples = t.times.size();
  if (samples < 3) return f;
  // Central differences over +-window/2 on the (uniform) contact grid: particle 1's bouncing
  // averages to rest, so it is "released" after its last impact, as the others are.
  const double step = (t.times.back() - t.times.front()) / static_cast<double>(samples - 1);
  const auto half =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(0.5 * window / step)));
  const std::size_t n = t.positions.front().size();
  for (std::size_t i = 0; i < n; ++i) {
    bool stopped = false;
    for (std::size_t s = half; s + half < samples; ++s) {
      const double v = (t.positions[s + half][i] - t.positions[s - half][i]) /
                       (t.times[s + half] - t.times[s - half]);
      if (!stopped && v > -0.5 * v_c) {
        f.compression.push_back({i, t.times[s], t.positions[s][i]});
        stopped = true;
      } else if (stopped && v > 0.5 * v_c) {
        f.release.push_back({i, t.times[s], t.positions[s][i]});
        break;
      }
    }
  }
  return f;
}

json fronts_json(const Fronts& f) {
  auto points = [](const std::vector<FrontPoint>& front) {
    json a = json::array();
    for (const FrontPoint& p : front) a.push_back({{"i", p.i}, {"t", p.t}, {"x", p.x}});
    return a;
  };
  return {{"compression", points(f.compression)}, {"release", points(f.release)}};
}

double front_speed(const std::vector<FrontPoint>& front, std::size_t from, std::size_t to) {
  double si = 0, st = 0, sii = 0, sit = 0, m = 0;
  for (const FrontPoint& p : front) {
    if (p.i < from || p.i > to) continue;
    const double i = static_cast<double>(p.i);
    si += i, st += p.t, sii += i * i, sit += i * p.t, m += 1;
  }
  const double slope = (m * sit - si * st) / (m * sii - si * si);  // time per site
  return 1.0 / std::abs(slope);
}

json oscillation_measurement(const std::vector<double>& e) {
  const double peak = *std::max_element(e.begin(), e.end());
  return {{"oscillations", count_local_maxima(e)}, {"end_over_peak", e.back() / peak}};
}

json oscillation_check(std::size_t j) {
  return check::all({check::of("oscillations", check::equals(static_cast<int>(j) - 1)),
                     check::of("end_over_peak", check::below(0.1))});
}

}  // namespace restitution::reproduction

namespace restitution {

using reproduction::g6;
using reproduction::json;

std::string tally_line(const json& claims) {
  std::string line;
  for (const char* kind : {"paper", "derived"}) {
    std::size_t rows = 0, agree = 0, disagree = 0;
    for (const auto& row : claims) {
      if (row.value("kind", "paper") != kind) continue;
      ++rows;
      agree += row["status"] == "agrees";
      disagree += row["status"] == "disagrees";
    }
    line += fmt::format(
        "{}{} {} rows: {} agree, {} disagree, {} not checkable", line.empty() ? "" : "; ",
        kind == std::string("paper") ? "the paper's claims:" : "derived here:", rows, agree,
        disagree, rows - agree - disagree);
  }
  return line;
}

json rejudge(const json& claims) {
  if (!claims.is_array()) throw std::invalid_argument("the claims are not a JSON array");
  json out = claims;
  for (json& row : out) {
    if (!row.is_object() || !row.contains("id") || !row.contains("measured") ||
        !row.contains("check"))
      throw std::invalid_argument("a row without id, measured and check: " +
                                  row.dump().substr(0, 80));
    try {
      reproduction::evaluate(row);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("row " + row["id"].dump() + ": " + e.what());
    } catch (const nlohmann::json::exception& e) {  // a value of the wrong type in a check
      throw std::invalid_argument("row " + row["id"].dump() + ": " + e.what());
    }
  }
  return out;
}

std::string claims_markdown(const nlohmann::json& claims, bool quick, const std::string& partial) {
  // A value as text: numbers to 6 digits at every depth, objects as "key = value", arrays in [].
  const std::function<std::string(const json&)> text = [&](const json& v) -> std::string {
    if (v.is_number_float()) return g6(v.get<double>());
    if (v.is_string()) return v.get<std::string>();
    if (!v.is_object() && !v.is_array()) return v.dump();
    std::string s = v.is_array() ? "[" : "";
    bool first = true;
    for (const auto& [key, value] : v.items()) {
      if (!first) s.append(", ");
      first = false;
      if (v.is_object()) s.append(key).append(" = ");
      if (value.is_object()) s.append("(");
      s.append(text(value));
      if (value.is_object()) s.append(")");
    }
    if (v.is_array()) s.append("]");
    return s;
  };
  auto cell = [&](const json& v) {
    std::string escaped;
    for (char ch : text(v)) escaped += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return escaped;
  };
  std::string md = "# The paper's claims, measured again\n\n";
  md += fmt::format(
      "Made by `build/restitution reproduce{}`. Status: *agrees* / *disagrees* by the check in "
      "each row, written in the code before the measurement and stored in claims.json "
      "(`check`); the status is that check applied to the measured value and nothing else "
      "(`build/restitution reproduce --rejudge claims.json` recomputes it). *not checkable* "
      "where the paper gives nothing to compare. Margin: the distance to the check's threshold "
      "in units of its tolerance (positive inside; rules.hpp). Rows *derived here* test the "
      "project's own model or theory, not the paper, and are tallied apart. Every judged value "
      "is a computed number or a count, never a wall-clock time, so the verdicts do not depend "
      "on the machine's load. Units: m = a = v_c = 1.\n\n",
      quick ? " --quick" : "");
  if (!partial.empty())
    md += "**Partial: " + partial + " stages done; the run was stopped or is still going.**\n\n";
  md += tally_line(claims) + "\n\n";
  auto margin_cell = [&](const json& row) -> std::string {
    if (!row.contains("margin") || !row["margin"].is_number()) return "";
    return fmt::format("{:+.3g}", row["margin"].get<double>());
  };
  for (const char* kind : {"paper", "derived"}) {
    md += kind == std::string("paper") ? "## The paper's claims\n\n" : "## Derived here\n\n";
    md += "| id | section | claim | paper | measured | status | margin | rule | command | note |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& row : claims) {
      if (row.value("kind", "paper") != kind) continue;
      md +=
          fmt::format("| {} | {} | {} | {} | {} | **{}** | {} | {} | `{}` | {} |\n",
                      cell(row["id"]), cell(row["section"]), cell(row["claim"]), cell(row["paper"]),
                      cell(row["measured"]), cell(row["status"]), margin_cell(row),
                      cell(row["rule"]), cell(row["command"]), cell(row["note"]));
    }
    md += "\n";
  }
  md +=
      "## Sensitivity\n\nEach judged row's verdict under other reasonable rules: its "
      "tolerances halved and doubled, and the other readings a row names. A verdict that "
      "flips is marked.\n\n| id | verdict | margin | other rules |\n|---|---|---|---|\n";
  for (const auto& row : claims) {
    if (!row.contains("sensitivity") || row["sensitivity"].empty()) continue;
    std::string others;
    for (const auto& [name, alt] : row["sensitivity"].items()) {
      const bool flips = alt.value("status", "") != row["status"];
      others += fmt::format("{}{}: {}{}", others.empty() ? "" : "; ", name,
                            alt.value("status", "?"), flips ? " (**flips**)" : "");
    }
    md += fmt::format("| {} | {} | {} | {} |\n", cell(row["id"]), cell(row["status"]),
                      margin_cell(row), others);
  }
  return md;
}

}  // namespace restitution

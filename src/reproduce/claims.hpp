#pragma once
// The machinery of the claims table (reproduce.hpp): rows with fixed rules, the context the
// stages share, and the small helpers several sections use. Private to src/reproduce/.
#include <fmt/format.h>

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "reproduce/reproduce.hpp"
#include "reproduce/rules.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/recorders.hpp"

namespace restitution::reproduction {

using json = nlohmann::json;
inline constexpr double pi = std::numbers::pi;
inline constexpr const char* reproduce_command = "build/restitution reproduce";

// A claim row: id, section, the claim in words (quoting the paper where it can), the paper's
// value, the measured value, the check that judges it (rules.hpp; null: not checkable), how the
// value is measured and why the check is this one, the command that measures it and a note.
// The check is written here, next to the claim, before any number is seen; the status comes
// only from judge(check, measured). A row is a claim of the paper or a result derived here (the
// project's own model or theory: tallied apart). Its sensitivity is the verdict under other
// reasonable rules: the tolerances halved and doubled (rules.hpp, scaled()), and any rule the
// row names in `alternatives`.
struct Row {
  std::string id, section, claim;
  json paper, measured;
  json check;       // rules.hpp; null: "not checkable"
  std::string how;  // what is measured and why this check
  std::string command, note = "";
  bool derived = false;  // derived here, not a claim of the paper
  std::vector<std::pair<std::string, json>> alternatives = {};  // (name, check)
};

// A row's status, margin and sensitivity (its verdict under the other rules) from its check,
// alternatives and measured value: Claims::add and rejudge() both come here.
void evaluate(json& row);

class Claims {
 public:
  explicit Claims(json& rows) : rows_(rows) {}
  void add(Row row);

 private:
  json& rows_;
};

struct Context {
  const ReproduceSettings& settings;
  Reproduction& out;
  Claims claims;
  double lambda = 0, kappa = 0;  // the homogeneous plateau at the largest n, for Fig. 3's lines
};

std::string g6(double x);  // 6 significant digits
std::vector<double> log_space(double from, double to, std::size_t count);
std::vector<std::size_t> log_sizes(std::size_t from, std::size_t to, std::size_t count);

// The observer every run is shown (ReproduceSettings::observer; may be null).
Observer* run_observer();
void set_run_observer(Observer* observer);
// Notes a run that did not reach a final result (reproduce.hpp, Reproduction::not_final);
// throws Interrupted for one that was stopped on request.
void require_final(StopReason reason, const std::string& what);
// The runs noted so far (reproduce() moves them into its result).
std::vector<std::string> take_not_final();

// The hard-wall run every stage makes: the chain's spectrum, `recorders` (and the run observer)
// shown the run, its result required final.
HardWallResult hard(const Chain& chain, std::initializer_list<Observer*> recorders = {},
                    const HardWallOptions& options = {});
std::vector<double> intervals(const HardWallResult& r);  // dt_p = t_{p+1} - t_p, p = 1..f-1
std::vector<std::size_t> all_modes(const Chain& c);      // 0-based, c.m. mode first
// E_j^(p), p = 0..f, of recorded mode column j.
std::vector<double> mode_column(const ModeEnergyRecorder& rec, std::size_t j);
json trajectory_json(const Trajectory& t);

// The compression and release fronts of a recorded trajectory (Figs. 2 and 8's guide lines): for
// each particle, the first sample at which its velocity, averaged over `window` (the impacts'
// median interval), has risen above -v_c/2, i.e. the front has stopped it, and the first after
// that above +v_c/2, the release front sending it back. Particles a front never reaches are
// left out. (The trajectory's contact part is on a uniform grid; its tail may be coarser.)
struct FrontPoint {
  std::size_t i;  // 0-based particle
  double t, x;
};
struct Fronts {
  std::vector<FrontPoint> compression, release;
};
Fronts fronts(const Trajectory& t, double v_c, double window);
json fronts_json(const Fronts& f);
// |d i / d t| of a front (sites per unit time) by least squares of t on i over i in [from, to].
double front_speed(const std::vector<FrontPoint>& front, std::size_t from, std::size_t to);

// "E_j almost makes j - 1 oscillations from 0 and back" (Figs. 4 and 10), one rule for both:
// j - 1 interior maxima of E_j^(p), p = 0..f, and E_j^(f) below 10% of its peak.
json oscillation_measurement(const std::vector<double>& e);  // oscillations, end_over_peak
json oscillation_check(std::size_t j);
inline constexpr const char* oscillation_how =
    "interior maxima of E_j^(p), p = 0..f; 'from 0 and back' read as ending below 10% of the peak";

// The stages, one paper section each (section*.cpp).
void section2_md(Context& ctx);           // Sec. II: the MD check
void section2_bracketing(Context& ctx);   // Sec. II: the fixed-step bracketing search
void section3_homogeneous(Context& ctx);  // Fig. 1, Eq. 16, the plateau
void section3_asymptote(Context& ctx);    // Eq. 16's limit: stored runs, the end-phase theory
void section3_nine(Context& ctx);         // Figs. 2-4: n = 9, k = 8
void section3_fig5(Context& ctx);         // Fig. 5: n = 1001, k = 1000
void section4_sweeps(Context& ctx);       // Figs. 6-7: cushioned sweeps
void section4_cushion33(Context& ctx);    // Figs. 8-11: n = 33, k_w/k_s = 0.2; large n
void section5_soft_wall(Context& ctx);    // Sec. V: soft walls
void section6_remarks(Context& ctx);      // Sec. VI: the high-frequency modes

}  // namespace restitution::reproduction

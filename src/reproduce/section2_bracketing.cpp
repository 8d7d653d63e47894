// Paper Sec. II: "a simple bracketing technique is sufficient to find the zero" of Eq. 13. The
// paper's algorithm written out here, independent of the engine's certified search: the mapping
// of Eqs. 11-13 with y_1(t) summed over the modes, a fixed-step sign-change search from each
// impact, then bisection; run on the paper's chains and compared with the exact engine.
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "reproduce/claims.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::reproduction {
namespace {

// One run of the bracketing algorithm.
struct BracketRun {
  std::vector<double> times;  // t_p, p = 1..f
  double eta = 0;
  bool proved = false;  // ended by the bound, not by the horizon or the impact cap
};

// The chain's modes in the paper's form: the c.m. mode as alpha_1 = A + B t (never divided by
// omega_1 = 0), the others by C_j (mass weighted), all at the last impact's time.
class Mapping {
 public:
  Mapping(const Chain& c, const Spectrum& s, double v_c)
      : g_(s.g), w_(s.omega), root_m1_(std::sqrt(c.masses[0])), c_(s.size()) {
    b_ = -v_c * std::sqrt(c.total_mass());  // every particle at -v_c, unstrained
  }
  // y_1 (tau) after the reference time, Eq. 13 (mass weighted: over sqrt(m_1)).
  double y1(double tau) const {
    double sum = g_[0] * (a_ + b_ * tau);
    for (std::size_t j = 1; j < c_.size(); ++j)
      sum += g_[j] * (c_[j].real() * std::cos(w_[j] * tau) + c_[j].imag() * std::sin(w_[j] * tau)) /
             w_[j];
    return sum / root_m1_;
  }
  // xdot_1 (tau), the velocity Eq. 12 takes.
  double x1_velocity(double tau) const {
    double sum = g_[0] * b_;
    for (std::size_t j = 1; j < c_.size(); ++j)
      sum += g_[j] * (c_[j].imag() * std::cos(w_[j] * tau) - c_[j].real() * std::sin(w_[j] * tau));
    return sum / root_m1_;
  }
  // The phases advanced by tau, then the wall's kick: Eqs. 11 and 12.
  void impact(double tau) {
    const double v = -x1_velocity(tau);
    a_ += b_ * tau;
    for (std::size_t j = 1; j < c_.size(); ++j) c_[j] *= std::polar(1.0, -w_[j] * tau);
    const double kick = 2 * root_m1_ * v;
    b_ += kick * g_[0];
    for (std::size_t j = 1; j < c_.size(); ++j) c_[j] += std::complex<double>(0, kick * g_[j]);
  }
  // No return is possible after this tau: the c.m. part of y_1 exceeds every internal excursion.
  double no_return_after() const {
    double reach = 0;
    for (std::size_t j = 1; j < c_.size(); ++j) reach += g_[j] * std::abs(c_[j]) / w_[j];
    if (b_ <= 0) return std::numeric_limits<double>::infinity();
    return std::max(0.0, (reach - g_[0] * a_) / (g_[0] * b_));
  }
  double cm_velocity(double total_mass) const { return b_ / std::sqrt(total_mass); }

 private:
  const std::vector<double>& g_;
  const std::vector<double>& w_;
  double root_m1_, a_ = 0, b_ = 0;
  std::vector<std::complex<double>> c_;
};

// Steps of h from each impact until y_1 changes sign, bisection to 1e-14 relative, the impulse
// per Eqs. 11-12; ends when the bound proves no return, after a flight of `horizon` without one,
// or at `max_impacts`.
BracketRun bracket(const Chain& c, const Spectrum& s, double h, double horizon,
                   std::size_t max_impacts) {
  const double v_c = 1.0;
  Mapping modes(c, s, v_c);
  BracketRun run;
  double t = 0;
  modes.impact(0.0);  // the first impact, at t = 0 with v_1 = v_c
  run.times.push_back(t);
  while (run.times.size() < max_impacts) {
    const double end = std::min(modes.no_return_after(), horizon);
    double lo = 0, hi = 0;
    bool found = false;
    for (std::size_t k = 1; !found; ++k) {
      const double tau = static_cast<double>(k) * h;
      if (tau > end + h) break;
      if (!(modes.y1(tau) > 0)) {
        lo = static_cast<double>(k - 1) * h, hi = tau, found = true;
      }
    }
    if (!found) {
      run.proved = end < horizon;
      break;
    }
    while (hi - lo > 1e-14 * hi) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (modes.y1(mid) > 0 ? lo : hi) = mid;
    }
    const double root = 0.5 * (lo + hi);
    modes.impact(root);
    t += root;
    run.times.push_back(t);
  }
  const double V = modes.cm_velocity(c.total_mass());
  run.eta = V * V / (v_c * v_c);
  return run;
}

struct Named {
  std::string name;
  Chain chain;
};

// The paper's chains: homogeneous (9, k = 8), 100, (1001, k = 1000); cushioned 33 at 40 ratios
// in [0.01, 1]; cushioned 0.2 at n = 10, 33, 100, 330, 1000.
std::vector<Named> paper_chains() {
  std::vector<Named> chains{{"homogeneous(9, k = 8)", homogeneous(9, 8.0)},
                            {"homogeneous(100)", homogeneous(100)},
                            {"homogeneous(1001, k = 1000)", homogeneous(1001, 1000.0)}};
  for (double r : log_space(0.01, 1.0, 40))
    chains.push_back({fmt::format("cushioned(33, {})", g6(r)), cushioned(33, r)});
  for (std::size_t n : {10u, 33u, 100u, 330u, 1000u})
    chains.push_back({fmt::format("cushioned({}, 0.2)", n), cushioned(n, 0.2)});
  return chains;
}

// The bracketing runs at one step against the exact engine, over all chains.
struct Tally {
  json mismatched = json::array();
  std::size_t mismatches = 0, impacts = 0, unproved = 0;
  double worst = 0, worst_matched = 0;
  std::string first;
};

// Where a run that did not match parts from the exact one: the first impact whose time
// differs by more than a quarter of the interval before it; an abrupt parting (times equal to
// 1e-9 at the impact before) is a root stepped over, a gradual one the chain's own sensitivity.
json parting(const std::string& name, const BracketRun& run, const HardWallResult& exact,
             double difference) {
  std::size_t parts = 0, drifts = 0;
  double before = 0;
  const std::size_t common = std::min(run.times.size(), exact.impact_times.size());
  for (std::size_t p = 1; p < common; ++p) {
    const double interval = exact.impact_times[p] - exact.impact_times[p - 1];
    const double apart = std::abs(run.times[p] - exact.impact_times[p]);
    if (!drifts && apart > 1e-9 * exact.impact_times[p]) drifts = p + 1;
    if (apart > 0.25 * interval) {
      parts = p + 1;
      break;
    }
    before = apart / exact.impact_times[p];
  }
  return {{"chain", name},
          {"f", run.times.size()},
          {"f_exact", exact.collisions},
          {"eta_difference", difference},
          {"apart_by_1e-9_from_impact", drifts},
          {"parts_at_impact", parts},
          {"relative_time_difference_before", before}};
}

// Each chain bracketed at each step h = fraction pi / omega_max: one tally per fraction.
std::vector<Tally> bracket_all(const std::vector<Named>& chains,
                               const std::vector<double>& fractions) {
  std::vector<Tally> tallies(fractions.size());
  for (const Named& item : chains) {
    const Chain& c = item.chain;
    const Spectrum s = spectrum(c);
    const HardWallResult exact = hard(c);
    const double omega_max = s.omega.back();
    const std::size_t cap = 10 * exact.collisions + 1000;
    for (std::size_t k = 0; k < fractions.size(); ++k) {
      const BracketRun run =
          bracket(c, s, fractions[k] * pi / omega_max, 10 * exact.contact_time, cap);
      Tally& tally = tallies[k];
      const double difference = std::abs(run.eta - exact.eta);
      tally.worst = std::max(tally.worst, difference);
      tally.impacts += run.times.size();
      tally.unproved += !run.proved;
      if (run.times.size() == exact.collisions && difference <= 1e-9) {
        tally.worst_matched = std::max(tally.worst_matched, difference);
        continue;
      }
      ++tally.mismatches;
      if (tally.first.empty()) tally.first = item.name;
      tally.mismatched.push_back(parting(item.name, run, exact, difference));
    }
  }
  return tallies;
}

// The exact engine against itself in long double, for the chains that did not match: how
// many digits of eta the chain allows any double computation.
json self_comparison(const std::vector<Named>& chains, const std::vector<Tally>& tallies) {
  json self = json::object();
  for (const Tally& tally : tallies)
    for (const json& m : tally.mismatched) {
      const std::string name = m["chain"].get<std::string>();
      if (self.contains(name)) continue;
      const auto it = std::find_if(chains.begin(), chains.end(),
                                   [&](const Named& x) { return x.name == name; });
      HardWallOptions extended;
      extended.precision = Precision::extended;
      const HardWallResult a = hard(it->chain), b = hard(it->chain, {}, extended);
      self[name] = {{"eta_double_minus_extended", a.eta - b.eta},
                    {"f_double", a.collisions},
                    {"f_extended", b.collisions}};
    }
  return self;
}

json summary(const Tally& t, std::size_t chains) {
  return json{{"all_match", t.mismatches == 0},
              {"mismatches", t.mismatches},
              {"chains", chains},
              {"worst_eta_difference", t.worst},
              {"worst_eta_difference_matched", t.worst_matched},
              {"first_mismatch", t.first},
              {"impacts", t.impacts},
              {"unproved_ends", t.unproved},
              {"mismatched", t.mismatched}};
}

// Another reading: a mismatch counts only on a chain whose exact double-precision run is
// itself reproducible (its long-double run within 1e-9 in eta, the same f); on a chaotic one
// no double-precision search can meet the rule.
bool all_match_where_reproducible(const Tally& tally, const json& self) {
  bool reproducible_match = true;
  for (const json& m : tally.mismatched) {
    const json& e = self[m["chain"].get<std::string>()];
    if (std::abs(e["eta_double_minus_extended"].get<double>()) <= 1e-9 &&
        e["f_double"] == e["f_extended"])
      reproducible_match = false;
  }
  return reproducible_match;
}

// Each mismatch and where it parts, then each chain's exact run against its long-double one.
std::string mismatch_note(const std::vector<double>& fractions, const std::vector<Tally>& tallies,
                          const json& self) {
  std::string note;
  for (std::size_t k = 0; k < fractions.size(); ++k)
    for (const json& m : tallies[k].mismatched)
      note += fmt::format(
          "{}{} (h = {} pi / omega_max): f = {} against {}, |eta - eta_exact| = {:.2g}; the "
          "impact times drift apart by 1e-9 (relative) from impact {} and part (a quarter "
          "interval) at impact {}, {:.1g} apart relative just before",
          note.empty() ? "" : "; ", m["chain"].get<std::string>(), fractions[k],
          m["f"].get<std::size_t>(), m["f_exact"].get<std::size_t>(),
          m["eta_difference"].get<double>(), m["apart_by_1e-9_from_impact"].get<std::size_t>(),
          m["parts_at_impact"].get<std::size_t>(),
          m["relative_time_difference_before"].get<double>());
  for (const auto& [name, e] : self.items()) {
    const double gap = std::abs(e["eta_double_minus_extended"].get<double>());
    note += fmt::format(
        "; the exact engine on {} against its own long-double run: eta {:.2g} apart, f = {} and "
        "{}{}",
        name, gap, e["f_double"].get<std::size_t>(), e["f_extended"].get<std::size_t>(),
        gap > 1e-9 ? " (chaotic at the 1e-9 level: docs/accuracy.md, Chaos)" : "");
  }
  if (note.empty()) note = "every chain matched at both steps";
  return note;
}

}  // namespace

void section2_bracketing(Context& ctx) {
  const std::vector<Named> chains = paper_chains();
  // The judged step, a twentieth of the fastest period, and a five times finer one.
  const std::vector<double> fractions{0.1, 0.02};
  const std::vector<Tally> tallies = bracket_all(chains, fractions);
  const json self = self_comparison(chains, tallies);
  json measured = summary(tallies[0], chains.size());
  measured["fine_step"] = summary(tallies[1], chains.size());
  measured["all_match_where_double_is_reproducible"] =
      all_match_where_reproducible(tallies[0], self);
  ctx.claims.add(
      {.id = "bracketing",
       .section = "II",
       .claim = "'A simple bracketing technique is sufficient to find the zero [of Eq. 13] since "
                "the approximate value of dt_{p-1} is known'",
       .paper = "sufficient",
       .measured = measured,
       .check = check::of("all_match", check::is_true()),
       .how = fmt::format(
           "the paper's mapping (Eqs. 11-13, c.m. mode as A + B t) with y_1 summed over the "
           "modes, stepped from each impact by h = 0.1 pi / omega_max (a twentieth of the "
           "fastest period) to the first sign change, bisected to 1e-14 relative; the run ends "
           "when the c.m. drift outruns every internal excursion (or after a flight of 10 "
           "contact times). 'Sufficient' read as: the same f and eta within 1e-9 of the exact "
           "engine (which certifies each first root) on all {} of the paper's chains: "
           "homogeneous (9, k = 8), 100, (1001, k = 1000); cushioned 33 at 40 ratios in "
           "[0.01, 1]; cushioned 0.2 at n = 10, 33, 100, 330, 1000",
           chains.size()),
       .command = "build/restitution hard --preset P --n N [--ratio R] --json  (the exact "
                  "engine; the bracketing search is src/reproduce/section2_bracketing.cpp)",
       .note = mismatch_note(fractions, tallies, self),
       .alternatives = {
           {"finer step 0.02 pi / omega_max", check::of("fine_step/all_match", check::is_true())},
           {"mismatches counted on reproducible chains only",
            check::of("all_match_where_double_is_reproducible", check::is_true())}}});
}

}  // namespace restitution::reproduction

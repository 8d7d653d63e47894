#include "reproduce/reproduce.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "reproduce/claims.hpp"

namespace restitution {

namespace {

struct Stage {
  const char* key;   // --stages name
  const char* name;  // the progress line's
  void (*run)(reproduction::Context&);
};

// In this order: section3_nine draws Fig. 3's plateau lines from section3_homogeneous's largest
// n (without it they are 0).
const std::vector<Stage>& stages() {
  using namespace reproduction;
  static const std::vector<Stage> all = {
      {"homogeneous", "homogeneous chains (Fig. 1, Eq. 16)", section3_homogeneous},
      {"asymptote", "Eq. 16's limit: stored runs and the end-phase theory", section3_asymptote},
      {"nine", "n = 9 chain (Figs. 2-4)", section3_nine},
      {"fig5", "n = 1001 chain (Fig. 5)", section3_fig5},
      {"cushion-sweeps", "cushioned sweeps (Figs. 6-7)", section4_sweeps},
      {"cushion33", "cushioned n = 33 and large n (Figs. 8-11)", section4_cushion33},
      {"soft", "soft walls (Sec. V)", section5_soft_wall},
      {"md", "molecular dynamics (Sec. II)", section2_md},
      {"bracketing", "bracketing search (Sec. II)", section2_bracketing},
      {"remarks", "remarks (Sec. VI)", section6_remarks},
  };
  return all;
}

}  // namespace

std::vector<std::string> reproduce_stages() {
  std::vector<std::string> keys;
  for (const Stage& s : stages()) keys.emplace_back(s.key);
  return keys;
}

Reproduction reproduce(const ReproduceSettings& settings, const ReproduceCheckpoint& checkpoint) {
  Reproduction out;
  reproduction::Context ctx{settings, out, reproduction::Claims(out.claims)};
  reproduction::set_run_observer(settings.observer);
  std::vector<const Stage*> chosen;
  for (const Stage& s : stages())
    if (settings.stages.empty() ||
        std::find(settings.stages.begin(), settings.stages.end(), s.key) != settings.stages.end())
      chosen.push_back(&s);
  for (const std::string& key : settings.stages) {
    const auto& all = stages();
    if (std::none_of(all.begin(), all.end(), [&](const Stage& s) { return key == s.key; }))
      throw std::invalid_argument("no reproduce stage " + key);
  }
  const int total = static_cast<int>(chosen.size());
  for (int i = 0; i < total; ++i) {
    if (settings.progress) settings.progress(chosen[static_cast<std::size_t>(i)]->name, i, total);
    chosen[static_cast<std::size_t>(i)]->run(ctx);
    if (checkpoint) checkpoint(out, i + 1, total);
  }
  if (settings.progress) settings.progress("done", total, total);
  out.not_final = reproduction::take_not_final();
  return out;
}

}  // namespace restitution

#include "reproduce/reproduce.hpp"

#include <string>
#include <utility>
#include <vector>

#include "reproduce/claims.hpp"

namespace restitution {

Reproduction reproduce(const ReproduceSettings& settings, const ReproduceCheckpoint& checkpoint) {
  Reproduction out;
  reproduction::Context ctx{settings, out, reproduction::Claims(out.claims)};
  using namespace reproduction;
  set_run_observer(settings.observer);
  const std::vector<std::pair<std::string, void (*)(Context&)>> stages = {
      {"homogeneous chains (Fig. 1, Eq. 16)", section3_homogeneous},
      {"n = 9 chain (Figs. 2-4)", section3_nine},
      {"n = 1001 chain (Fig. 5)", section3_fig5},
      {"cushioned sweeps (Figs. 6-7)", section4_sweeps},
      {"cushioned n = 33 and large n (Figs. 8-11)", section4_cushion33},
      {"soft walls (Sec. V)", section5_soft_wall},
      {"molecular dynamics (Sec. II)", section2_md},
  };
  const int total = static_cast<int>(stages.size());
  for (int i = 0; i < total; ++i) {
    if (settings.progress) settings.progress(stages[i].first, i, total);
    stages[i].second(ctx);
    if (checkpoint) checkpoint(out, i + 1, total);
  }
  if (settings.progress) settings.progress("done", total, total);
  out.not_final = reproduction::take_not_final();
  return out;
}

}  // namespace restitution

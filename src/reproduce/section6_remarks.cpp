// The claims of paper Sec. VI, the concluding remarks.
#include <algorithm>
#include <string>
#include <vector>

#include "reproduce/claims.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/recorders.hpp"
#include "restitution/stats.hpp"

namespace restitution::reproduction {

void section6_remarks(Context& ctx) {
  // "The higher frequency modes play a minimal role in both homogeneous and inhomogeneous
  // chains": the share of the energy left in the internal modes after the collision that sits in
  // the upper half of the band, omega_j > omega_max / 2.
  auto upper_share = [](const Chain& c) {
    FinalModeRecorder final_modes;
    hard(c, {&final_modes});
    const std::vector<double>& E = final_modes.energies();
    const std::vector<double>& w = final_modes.omega();
    const double half = 0.5 * *std::max_element(w.begin(), w.end());
    double lost = 0, upper = 0;
    for (std::size_t j = 1; j < E.size(); ++j) {
      lost += E[j];
      if (w[j] > half) upper += E[j];
    }
    return upper / lost;
  };
  json shares = json::object();
  double largest = 0;
  std::vector<double> ns, homogeneous_shares;
  for (std::size_t n : {100u, 1000u, 10000u}) {
    const double s = upper_share(homogeneous(n));
    shares[fmt::format("homogeneous n={}", n)] = s;
    largest = std::max(largest, s);
    ns.push_back(static_cast<double>(n));
    homogeneous_shares.push_back(s);
  }
  for (std::size_t n : {101u, 1001u}) {
    const double s = upper_share(cushioned(n, 0.2));
    shares[fmt::format("cushioned n={}, k_w/k_s = 0.2", n)] = s;
    largest = std::max(largest, s);
  }
  const double exponent = -fit_power_law(ns, homogeneous_shares).beta;
  ctx.claims.add(
      {.id = "vi_high_frequency",
       .section = "VI",
       .claim = "'The higher frequency modes play a minimal role in both homogeneous and "
                "inhomogeneous chains'",
       .paper = "minimal",
       .measured = {{"largest_share", largest},
                    {"shares", shares},
                    {"homogeneous_share_exponent", exponent}},
       .check = check::of("largest_share", check::at_most(0.1)),
       .how = "after the hard-wall collision, the share of the lost energy sum_{j>=2} E_j^(f) "
              "held by the modes with omega_j > omega_max / 2 (the upper half of the band), "
              "homogeneous n = 100, 1000, 10000 and cushioned (k_w/k_s = 0.2) n = 101, 1001; "
              "'minimal' read as at most a tenth, the largest over the chains",
       .command = "build/restitution hard [--preset cushioned --ratio 0.2] --n N --record modes",
       .note = fmt::format("the homogeneous shares fall as n^{:.3f} (fitted over n = 100, "
                           "1000, 10000; a leading-order theory predicts n^(-1/3); not judged)",
                           exponent)});
}

}  // namespace restitution::reproduction

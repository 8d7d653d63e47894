#pragma once
// The continuum limit of the cushioned chain (paper Sec. IV, Fig. 9's contact time): the weak
// half and the stiff half as two elastic rods of equal mass, joined end to end, the weak end
// hitting a hard wall at speed v_c. Time unit T_w = n sqrt(m/k_w), the weak half's round trip.
//
// Rigid stiff half (k_w/k_s -> 0), solved by hand. Weak rod: impedance Z = sqrt(k_w m) / a, one
// way transit T_w/2; stiff half: a mass M = n m / 2, so M / Z = T_w / 2. Along a rod P + Z v is
// carried away from the wall and P - Z v towards it (P compression, v velocity away from the
// wall). The wall's compression front reaches the mass at T_w/2 carrying P + Z v = Z v_c, so
// from then on M dV/dt = P = Z v_c - Z V: V = v_c - 2 v_c exp(-s / (T_w/2)), s = t - T_w/2. The
// mass sends back P - Z V = Z v_c (4 exp(-s / (T_w/2)) - 1), which reaches the clamped end
// (v = 0, so P_wall = that) a transit later: the wall force vanishes at s = (T_w/2) ln 4, i.e.
// the main contact ends at t = (1 + ln(4)/2) T_w = 1.693 T_w. The waves reflected after
// 1.5 T_w do not reach the wall before 2 T_w, so they cannot change this; they decide whether
// the freed end comes back (the numerical model below follows them).
//
// Any k_w/k_s: both halves as rods (stiff transit sqrt(k_w/k_s) T_w/2, impedance
// sqrt(k_s/k_w) Z), followed exactly by their characteristics on a time grid that divides both
// transits; the only approximation is the stiff transit rounded to the grid (below 1e-5 T_w).
// The rebound follows from the wall's impulse J = integral of P at the wall end: the rods' total
// momentum goes from -M v_c to J - M v_c, M the two rods' mass (each impedance times transit).
#include <utility>
#include <vector>

namespace restitution::reproduction {

inline constexpr double rigid_main_contact_end = 1.6931471805599453;  // 1 + ln(4)/2 (T_w)

struct RodContact {
  std::vector<std::pair<double, double>> contacts;  // [start, end] of each wall contact (T_w)
  double main_end = 0;                              // end of the first contact (T_w)
  double contact_time = 0;                          // end of the last contact (T_w)
  double eta = 0;  // (V_after / v_c)^2, V_after = J / M - v_c, J the wall's total impulse
};

// ratio = k_w / k_s in (0, 1]; followed until `until` T_w (the chain has left well before 4).
RodContact cushion_rods(double ratio, double until = 4.0, int steps_per_transit = 20000);

}  // namespace restitution::reproduction

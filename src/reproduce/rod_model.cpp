#include "reproduce/rod_model.hpp"

#include <cmath>
#include <cstddef>

namespace restitution::reproduction {

RodContact cushion_rods(double ratio, double until, int steps_per_transit) {
  // Units: T_w = 1, v_c = 1, Z_w = 1. Each rod is a pair of delay lines: `up` holds P + Z v
  // travelling away from the wall, `down` P - Z v travelling towards it, one slot per step.
  const double h = 0.5 / steps_per_transit;
  const auto nw = static_cast<std::size_t>(steps_per_transit);
  const auto ns = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::llround(steps_per_transit * std::sqrt(ratio))));
  const double zw = 1.0, zs = 1.0 / std::sqrt(ratio);
  const auto steps = static_cast<std::size_t>(std::ceil(until / h));
  // Emissions by step; a wave emitted at step k at one end arrives at the other at k + transit.
  // Before t = 0 every rod moves uniformly at v = -1 with P = 0: P + Z v = -Z, P - Z v = +Z.
  std::vector<double> wall_up(steps + 1), joint_down_w(steps + 1);
  std::vector<double> joint_up_s(steps + 1), end_down_s(steps + 1);
  auto arrived = [](const std::vector<double>& line, std::size_t k, std::size_t delay,
                    double before) { return k >= delay ? line[k - delay] : before; };
  RodContact out;
  bool touching = true;
  double u0 = 0, start = 0;  // the wall end's distance from the wall
  double impulse = 0;        // J, the wall force summed over the steps in contact
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    // The wall end: clamped while the wall pushes (P >= 0), free (P = 0) while away from it.
    const double in_wall = arrived(joint_down_w, k, nw, zw);
    double p = 0, v = 0;
    if (touching) {
      p = in_wall;
      if (p < 0) {
        touching = false;
        out.contacts.emplace_back(start, t);
      }
    }
    if (!touching) {
      p = 0;
      v = -in_wall / zw;
      u0 += v * h;
      if (u0 <= 0 && v < 0) {
        touching = true, u0 = 0, start = t;
        p = in_wall, v = 0;
      }
    }
    if (touching) impulse += p * h;
    wall_up[k] = p + zw * v;
    // The joint: velocity and force continuous, each rod's outgoing wave from the incoming ones.
    const double from_w = arrived(wall_up, k, nw, -zw), from_s = arrived(end_down_s, k, ns, zs);
    const double vj = (from_w - from_s) / (zw + zs), pj = from_w - zw * vj;
    joint_down_w[k] = pj - zw * vj;
    joint_up_s[k] = pj + zs * vj;
    // The far end of the stiff rod is free: P = 0 reflects the wave with its sign changed.
    end_down_s[k] = -arrived(joint_up_s, k, ns, -zs);
  }
  if (touching) out.contacts.emplace_back(start, until);
  out.main_end = out.contacts.front().second;
  out.contact_time = out.contacts.back().second;
  // Each rod's mass is its impedance times its transit (Z = mass per length times c).
  const double mass = (zw * static_cast<double>(nw) + zs * static_cast<double>(ns)) * h;
  const double after = impulse / mass - 1.0;
  out.eta = after * after;
  return out;
}

}  // namespace restitution::reproduction

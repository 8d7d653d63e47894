#include "restitution/schema.hpp"

#include <cctype>
#include <stdexcept>

namespace restitution {
namespace {

using H = HardWallResult;
constexpr Field<H> hard_fields[] = {
    {"n", "", "number of particles", true, &H::n},
    {"eta", "", "K_a / K_b: translational kinetic energy after / before (Eq. 1)", true, &H::eta},
    {"velocity_ratio", "", "e = V_after / v_c = sqrt(eta), the engineering coefficient", true,
     &H::velocity_ratio},
    {"inelasticity", "", "1 - eta as E_internal / E_0 at the end: full relative precision", true,
     &H::inelasticity},
    {"collisions", "", "f: impacts of particle 1, the one at t = 0 included", true, &H::collisions},
    {"contact_time", "t0", "T = t_f - t_1, first to last impact", true, &H::contact_time},
    {"energy_error", "", "abs(E_end - E_0) / E_0, E the total energy", true, &H::energy_error},
    {"cm_velocity", "a/t0", "V_after, c.m. velocity after the last impact", false, &H::cm_velocity},
    {"impulse", "m a/t0", "sum_p 2 m_1 v_p, total impulse from the wall", false, &H::impulse},
    {"plateau_interval", "t0", "median of dt_p = t_{p+1} - t_p; 0 if f < 2", false,
     &H::plateau_interval},
    {"plateau_speed", "a/t0", "median of the impact speeds v_p", false, &H::plateau_speed},
    {"lambda", "", "plateau_interval / sqrt(m_1 / k_1) (the paper's lambda)", true, &H::lambda},
    {"kappa", "", "plateau_speed / v_c (the paper's kappa)", true, &H::kappa},
    {"grazes", "", "touches within rounding of the wall with no impulse", false, &H::grazes},
    {"passes", "", "passes over all modes (search evaluations + one per impact)", false,
     &H::passes},
    {"evaluations", "", "search jets: passes and Taylor-model evaluations alike", false,
     &H::evaluations},
    {"stop_reason", "", "receded (proved over), max_impacts or horizon (not final)", true,
     &H::stop_reason},
    {"impact_times", "t0", "t_p, p = 1..f; t_1 = 0", false, &H::impact_times},
    {"impact_speeds", "a/t0", "v_p = -xdot_1(t_p^-), p = 1..f; v_1 = v_c", false,
     &H::impact_speeds},
};

using S = SoftWallResult;
constexpr Field<S> soft_fields[] = {
    {"n", "", "number of particles", true, &S::n},
    {"eta", "", "K_a / K_b: translational kinetic energy after / before (Eq. 1)", true, &S::eta},
    {"velocity_ratio", "", "e = V_after / v_c", true, &S::velocity_ratio},
    {"inelasticity", "", "1 - eta as E_internal / E_0 at the end: full relative precision", true,
     &S::inelasticity},
    {"collisions", "", "contact phases (x_1 < 0), the one from t = 0 included", true,
     &S::collisions},
    {"contact_time", "t0", "first contact start (t = 0) to last contact end", true,
     &S::contact_time},
    {"energy_error", "", "abs(E_end - E_0) / E_0", true, &S::energy_error},
    {"cm_velocity", "a/t0", "V_after", false, &S::cm_velocity},
    {"passes", "", "O(n) passes over the modes (each switch adds an O(n^2) basis change)", false,
     &S::passes},
    {"grazes", "", "touches within rounding of x_1 = 0 with no switch", false, &S::grazes},
    {"stop_reason", "", "receded (proved over), max_impacts or horizon (not final)", true,
     &S::stop_reason},
    {"impact_times", "t0", "contact starts; the first at t = 0", false, &S::impact_times},
    {"contact_ends", "t0", "contact ends", false, &S::contact_ends},
    {"impact_speeds", "a/t0", "-xdot_1 at each contact start", false, &S::impact_speeds},
};

using W = WellResult;
constexpr Field<W> well_fields[] = {
    {"n", "", "number of particles", true, &W::n},
    {"eta", "", "(V(t_half) / v_c)^2, the c.m. energy ratio after half a period", true, &W::eta},
    {"velocity_ratio", "", "V(t_half) / v_c (positive: moving away)", true, &W::velocity_ratio},
    {"inelasticity", "", "1 - eta, summed without cancellation", true, &W::inelasticity},
    {"half_period", "t0", "t_half = pi / omega'_1, the collision's duration", true,
     &W::half_period},
    {"lowest_frequency", "1/t0", "omega'_1, the lowest mode of K' (exact)", true,
     &W::lowest_frequency},
    {"cm_weight", "", "c_1^2 = (e'_1 . e_cm)^2: the share of E_0 in the lowest mode", false,
     &W::cm_weight},
    {"energy_error", "", "0: one harmonic system, solved in closed form", false, &W::energy_error},
    {"stop_reason", "", "half_period", true, &W::stop_reason},
};

using D = MdResult;
constexpr Field<D> md_fields[] = {
    {"n", "", "number of particles", true, &D::n},
    {"eta", "", "K_a / K_b from the c.m. velocity at the end (Eq. 1)", true, &D::eta},
    {"velocity_ratio", "", "V_end / v_c", true, &D::velocity_ratio},
    {"collisions", "", "hard wall: impacts (t = 0 included); soft, well: contact phases", true,
     &D::collisions},
    {"contact_time", "t0", "first contact to the last impact or contact end", true,
     &D::contact_time},
    {"energy_drift", "", "max over the run of abs(E(t) / E_0 - 1)", true, &D::energy_drift},
    {"steps", "", "integration steps (a step cut at an impact counts as one)", true, &D::steps},
    {"end_time", "t0", "when the run stopped", true, &D::end_time},
    {"dt", "t0", "the time step used", true, &D::dt},
    {"duration", "t0", "the time limit used (well: the run time)", false, &D::duration},
    {"stop_reason", "",
     "receded (proved over), duration (well), quiet (bonds that can break: no contact for the "
     "stated time) or horizon, unstable (not final)",
     true, &D::stop_reason},
    {"impact_times", "t0", "hard wall: t_p; soft walls: contact starts", false, &D::impact_times},
    {"impact_speeds", "a/t0", "hard wall: v_p; soft walls: entry speeds", false, &D::impact_speeds},
};

using C = CollideResult;
constexpr Field<C> collide_fields[] = {
    {"n", "", "particles of chain A (left, moving right at v_A)", true, &C::n},
    {"other_n", "", "particles of chain B (right, moving left at v_B)", true, &C::other_n},
    {"restitution_coefficient", "", "e = (V_B' - V_A') / (V_A - V_B), c.m. velocities", true,
     &C::restitution_coefficient},
    {"eta", "", "e^2: relative c.m. kinetic energy after / before", true, &C::eta},
    {"collisions", "", "contacts of A's last and B's first mass (t = 0 included)", true,
     &C::collisions},
    {"contact_time", "t0", "first contact to the last", true, &C::contact_time},
    {"energy_error", "", "abs(E_end - E_0) / E_0, E the total energy", true, &C::energy_error},
    {"momentum_error", "", "abs(P_end - P_0) / (M_A v_A + M_B v_B)", true, &C::momentum_error},
    {"velocity_a", "a/t0", "V_A' after the last contact", true, &C::velocity_a},
    {"velocity_b", "a/t0", "V_B' after the last contact", true, &C::velocity_b},
    {"internal_energy_a", "m a^2/t0^2", "A's internal energy at the end", false,
     &C::internal_energy_a},
    {"internal_energy_b", "m a^2/t0^2", "B's internal energy at the end", false,
     &C::internal_energy_b},
    {"grazes", "", "touches within rounding with no impulse", false, &C::grazes},
    {"evaluations", "", "passes over both chains' modes", false, &C::evaluations},
    {"stop_reason", "", "receded (proved over), max_impacts or horizon (not final)", true,
     &C::stop_reason},
    {"impact_times", "t0", "t_p", false, &C::impact_times},
    {"impact_speeds", "a/t0", "w_p, closing speed of the two contact masses", false,
     &C::impact_speeds},
    {"impact_impulses", "m a/t0", "J_p, the impulse on B (-J_p on A)", false, &C::impact_impulses},
};

using P = PerturbativeResult;
constexpr Field<P> perturbative_fields[] = {
    {"eta_perturbative", "", "1 - Eq. 20 (second-order perturbation theory, any chain)", true,
     &P::eta_perturbative},
    {"inelasticity_perturbative", "", "Eq. 20", true, &P::inelasticity_perturbative},
    {"eta_asymptotic", "", "1 - Eq. 21 as printed (homogeneous chains; null otherwise)", true,
     &P::eta_asymptotic},
    {"inelasticity_asymptotic", "", "Eq. 21 as printed (homogeneous chains; null otherwise)", true,
     &P::inelasticity_asymptotic},
    {"lowest_frequency_first_order", "1/t0", "omega'_1 = sqrt(zeta / M), Eq. 17", true,
     &P::lowest_frequency_first_order},
};

constexpr OptionDoc chain_docs[] = {
    {"preset", "",
     "chain preset: homogeneous (k_i = k), cushioned (weak front half, K = 1), random "
     "(k_i = 1 +- spread)"},
    {"n", "", "number of particles n >= 2"},
    {"k", "m/t0^2", "spring constant of the homogeneous chain"},
    {"ratio", "", "cushion ratio k_w / k_s in (0, 1]"},
    {"seed", "", "random chain seed"},
    {"spread", "", "random springs k_i = 1 + spread (2u - 1), spread in [0, 1)"},
    {"mass-spread", "", "random masses m_i = 1 + mass_spread (2u - 1), in [0, 1)"},
    {"chain", "",
     "chain file (JSON): {\"springs\": [...], \"masses\": [...]}; masses optional (default 1); "
     "excludes the preset options"},
    {"solver", "",
     "spectrum solver: auto (closed form for homogeneous chains), closed-form, general, lapack "
     "(LAPACK dqds + dlar1v: slower, a cross-check of general)"},
    {"threads", "",
     "most threads for the long loops (0: OMP_NUM_THREADS or all cores, fewer while other "
     "processes hold them); results are bit-identical for any count"},
};

constexpr OptionDoc hard_docs[] = {
    {"velocity", "a/t0", "approach speed v_c; eta does not depend on it"},
    {"max-impacts", "",
     "stop after this many impacts (default 100 (n + M/m_1) + 1000, 0 in Python); the result is "
     "then not final"},
    {"precision", "",
     "double, or extended: the whole mapping in long double (64-bit mantissa), ~40x slower; a "
     "check of the double result's digits"},
    {"check-digits", "",
     "run the mapping a second time in extended precision (long double, reference search) and "
     "report how many digits of eta the two runs share (JSON: check_digits); ~12-14 on "
     "non-chaotic chains, a few on chaotic ones (docs/accuracy.md)"},
    {"reference", "",
     "the reference search (about 5 passes over the modes per impact) instead of the fast path "
     "(anchored phases and Taylor models, about 1); the same eta to ~1e-13"},
    {"engine", "",
     "hard-wall engine: auto (convolution from n = 3000), modes (event-driven normal modes, "
     "O(n^2)) or convolution (particle 1's causal convolution on FFTs, O(n log^2 n))"},
    {"record", "",
     "records to write into --out: impacts (impacts.csv: t_p, dt_p, v_p), modes "
     "(mode_energies.csv: E_j after each impact for --modes; final_modes.csv: E_j^(f), omega_j, "
     "g_j for all j), trajectory (trajectory.csv: x_i(t), n <= 4000)"},
    {"modes", "",
     "modes for mode_energies.csv, 1-based (1 = c.m.), e.g. 1,2,3,4 or all (default: all for "
     "n <= 64, else 1..10)"},
    {"record-dt", "t0", "trajectory time step (default: 1/20 of the fastest mode's period)"},
    {"threads", "", "most threads for the long loops (0: automatic); bit-identical for any count"},
    {"checkpoint", "",
     "checkpoint file, rewritten atomically every --checkpoint-every seconds and when the run "
     "is interrupted; --resume continues from it, bit for bit"},
    {"checkpoint-every", "s", "seconds between checkpoints"},
    {"resume", "", "continue the run of this checkpoint file (its inputs come from the file)"},
};

constexpr OptionDoc soft_docs[] = {
    {"zeta", "m/t0^2", "wall stiffness zeta"},
    {"model", "",
     "one-sided (force -zeta x_1 while x_1 < 0, the physical wall) or well (zeta x_1^2 / 2 on "
     "both sides, the paper's model)"},
    {"velocity", "a/t0", "approach speed v_c"},
    {"max-impacts", "",
     "stop after this many contact phases (default 100 (n + M/m_1) + 1000, 0 in Python); not "
     "final then"},
    {"threads", "", "most threads for the long loops (0: automatic); bit-identical for any count"},
};

constexpr OptionDoc md_docs[] = {
    {"integrator", "",
     "euler-cromer (order 1, the paper's), velocity-verlet (order 2) or yoshida4 (Yoshida's "
     "composition of three Verlet steps, order 4)"},
    {"dt", "t0", "time step (0: 0.001 sqrt(m_min / k_max), with zeta counted for soft walls)"},
    {"wall", "", "hard, soft (one-sided -zeta x_1 for x_1 < 0) or well (zeta x_1^2 / 2)"},
    {"zeta", "m/t0^2", "soft wall stiffness (needed by soft and well)"},
    {"impact", "",
     "wall crossings: located (cut the step where x_1 reaches 0: keeps the integrator's order), "
     "step-end (hard: reflect at the end of the step, the paper's; soft: no cut), auto "
     "(Euler-Cromer step-end, Verlet located)"},
    {"velocity", "a/t0", "approach speed v_c"},
    {"duration", "t0",
     "well: run time (0: half the period of its lowest mode); hard, soft: give up after it "
     "(0: 100 (2 n sqrt(m_max / k_min) + 10))"},
    {"record-dt", "t0", "trajectory sampling interval (default: 100 steps)"},
    {"bond", "",
     "force law between neighbours, r the stretch: harmonic (k r^2/2), fpu-alpha (+ alpha "
     "r^3/3), fpu-beta (+ beta r^4/4), toda ((a/b) e^(-b r) + a r), lennard-jones (minimum at "
     "r = 0, k = 72 eps/a^2), hertz (contact only, force k_H (-r)^(3/2))"},
    {"alpha", "m/(t0^2 a)", "fpu-alpha cubic coefficient"},
    {"beta", "m/(t0^2 a^2)", "fpu-beta quartic coefficient"},
    {"toda-a", "m a/t0^2", "toda force scale a (default k / b)"},
    {"toda-b", "1/a", "toda inverse length b (default k / a)"},
    {"epsilon", "m a^2/t0^2", "lennard-jones well depth (default k a^2 / 72)"},
    {"hertz-k", "m/(t0^2 a^(1/2))", "hertz stiffness k_H (default: the chain's k)"},
    {"velocity-scan", "a/t0",
     "FROM:TO:COUNT: eta at COUNT log-spaced speeds into --out (velocity_scan.csv and a figure)"},
};

constexpr OptionDoc collide_docs[] = {
    {"other-preset", "",
     "chain B's preset (default: A's); B's options not given are A's (none of "
     "--other-preset/n/k/ratio/seed/chain: "
     "B is A's mirror image)"},
    {"other-n", "", "particles of chain B"},
    {"other-k", "m/t0^2", "chain B's spring constant (homogeneous)"},
    {"other-ratio", "", "chain B's cushion ratio (cushioned)"},
    {"other-seed", "", "chain B's seed (random)"},
    {"other-chain", "", "chain B from a chain file (JSON), its particle 1 the contact one"},
    {"velocity", "a/t0", "v_A: chain A moves right"},
    {"other-velocity", "a/t0", "v_B: chain B moves left"},
    {"max-impacts", "",
     "stop after this many contacts (default 100 (n_A + n_B + M_A/m_a + M_B/m_b) + 1000)"},
    {"record", "",
     "records to write into --out: impacts (impacts.csv: t_p, dt_p, w_p, J_p), modes "
     "(final_modes_a.csv, final_modes_b.csv: omega_j, E_j at the end)"},
};

constexpr OptionDoc spectrum_docs[] = {
    {"zeta", "m/t0^2", "wall spring on particle 1: the modes of K' (paper Sec. V)"},
};

}  // namespace

template <>
std::span<const Field<HardWallResult>> fields<HardWallResult>() {
  return hard_fields;
}
template <>
std::span<const Field<SoftWallResult>> fields<SoftWallResult>() {
  return soft_fields;
}
template <>
std::span<const Field<WellResult>> fields<WellResult>() {
  return well_fields;
}
template <>
std::span<const Field<MdResult>> fields<MdResult>() {
  return md_fields;
}
template <>
std::span<const Field<PerturbativeResult>> fields<PerturbativeResult>() {
  return perturbative_fields;
}
template <>
std::span<const Field<CollideResult>> fields<CollideResult>() {
  return collide_fields;
}

std::span<const OptionDoc> option_docs(OptionGroup group) {
  switch (group) {
    case OptionGroup::chain:
      return chain_docs;
    case OptionGroup::hard:
      return hard_docs;
    case OptionGroup::soft:
      return soft_docs;
    case OptionGroup::md:
      return md_docs;
    case OptionGroup::spectrum:
      return spectrum_docs;
    case OptionGroup::collide:
      return collide_docs;
  }
  return {};
}

std::string option_help(OptionGroup group, std::string_view name) {
  for (const OptionDoc& d : option_docs(group)) {
    if (name == d.name) {
      std::string text = d.doc;
      text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
      if (*d.unit != '\0') text += std::string(" (") + d.unit + ")";
      return text;
    }
  }
  throw std::logic_error("option_help: no description of '" + std::string(name) + "'");
}

}  // namespace restitution

// Two chains colliding (collide.hpp) and thermal samples (thermal.hpp).
#include <optional>

#include "bind.hpp"
#include "restitution/collide.hpp"
#include "restitution/soft_wall.hpp"
#include "restitution/thermal.hpp"
#include "run/run_support.hpp"

namespace restitution::python {

static_assert(max_thermal_samples == 1'000'000, "thermal_samples' docstring names the bound");

void bind_collide(py::module_& m) {
  py::class_<CollideResult> cls(m, "CollideResult", R"(Two chains colliding: the outcome.

>>> r = restitution.collide(restitution.homogeneous(20), restitution.homogeneous(40))
>>> r.collisions > 1, abs(r.restitution_coefficient - 0.5) < 0.05
(True, True)
)");
  bind_fields<CollideResult>(cls, [](const CollideResult& r) -> const CollideResult& { return r; });
  m.def(
      "collide",
      [](const Chain& a, const std::optional<Chain>& given_b, double velocity,
         double other_velocity, std::size_t max_impacts, const std::string& solver,
         double temperature, std::uint64_t seed) {
        // The default b makes the collision symmetric about the contact (a's last mass, b's
        // first): a's mirror image, so that a cold run is a's last mass on a hard wall.
        const Chain b = given_b ? *given_b : reversed(a);
        CollideOptions o;
        o.velocity = velocity;
        o.other_velocity = other_velocity;
        o.max_impacts = max_impacts;
        o.temperature = temperature;
        o.seed = seed;
        const SpectrumSolver s = parse<SpectrumSolver>(solver, "solver");
        PythonInterrupt interrupt;
        CollideResult r;
        {
          py::gil_scoped_release release;
          r = collide(a, b, o, s, &interrupt);
        }
        interrupt.raise_if_interrupted();
        warn_if_not_final(r.stop_reason, "collide");
        return r;
      },
      py::arg("a"), py::arg("b") = py::none(), py::arg("velocity") = 1.0,
      py::arg("other_velocity") = 0.0, py::arg("max_impacts") = 0, py::arg("solver") = "auto",
      py::arg("temperature") = 0.0, py::arg("seed") = 1,
      R"(Chain a (left, moving right at velocity) hits chain b (right, moving left at
other_velocity), solved exactly in both chains' normal modes (conventions.md, "Beyond the
paper"): a's last mass touches b's first. b=None: a's mirror image, a.reversed(), so that the
collision is symmetric and a cold one has the eta of hard_wall(a.reversed()) at any speeds.
temperature > 0: both chains start thermal (seed: a's draws, b's from a second stream).

>>> r = restitution.collide(restitution.cushioned(33, 0.2))
>>> wall = restitution.hard_wall(restitution.cushioned(33, 0.2).reversed())
>>> round(r.eta, 9) == round(wall.eta, 9)
True
)");
  m.def(
      "thermal_samples",
      [](const Chain& chain, double temperature, const py::int_& samples_given, std::uint64_t seed,
         const std::string& wall, double zeta, double velocity, const std::string& solver) {
        const WallKind w = parse<WallKind>(wall, "wall");
        if (w == WallKind::well) throw InputError("wall", "thermal runs: hard or soft");
        // Compared as Python ints, so that -1 and 10**30 are the same ValueError as 0 and 10**12.
        if (samples_given < py::int_(1) || samples_given > py::int_(max_thermal_samples))
          throw InputError("samples", "must be from 1 to " + std::to_string(max_thermal_samples) +
                                          ", got " + py::repr(samples_given).cast<std::string>());
        const auto samples = samples_given.cast<std::size_t>();
        validate(chain);
        const SpectrumSolver solver_kind = parse<SpectrumSolver>(solver, "solver");
        PythonInterrupt interrupt;
        const Spectrum s = chosen_spectrum(chain, py::none(), solver_kind, interrupt);
        interrupt.raise_if_interrupted();
        run::ThermalDraws draws;
        {
          py::gil_scoped_release release;
          // Ctrl-C: each run polls the observer, and the loop between runs (short runs may
          // never reach a poll); an interrupted draw is not counted.
          draws = run::thermal_draws(
              seed, samples,
              [&](std::uint64_t draw_seed) {
                if (w == WallKind::hard) {
                  const HardWallResult h =
                      hard_wall_thermal(chain, s, velocity, temperature, draw_seed, &interrupt);
                  return run::ThermalDraw{h.eta, h.velocity_ratio, h.collisions, h.stop_reason};
                }
                const SoftWallResult h =
                    soft_wall_thermal(chain, s, zeta, velocity, temperature, draw_seed, &interrupt);
                return run::ThermalDraw{h.eta, h.velocity_ratio, h.collisions, h.stop_reason};
              },
              nullptr, [&] { return !interrupt.between_runs(); }, nullptr);
        }
        interrupt.raise_if_interrupted();
        const ThermalSummary sum =
            summarize_thermal(draws.eta, draws.e, temperature, chain.total_mass(), velocity);
        py::dict d;
        d["samples"] = sum.samples;
        d["eta_mean"] = sum.eta_mean;
        d["eta_std"] = sum.eta_std;
        d["eta_quantiles"] =
            std::vector<double>(sum.eta_quantiles.begin(), sum.eta_quantiles.end());
        d["velocity_ratio_mean"] = sum.velocity_ratio_mean;
        d["p_eta_above_1"] = sum.p_eta_above_1;
        d["tasaki_ratio"] = sum.tasaki_ratio;
        d["not_final"] = draws.not_final;
        d["eta"] =
            py::array_t<double>(static_cast<py::ssize_t>(draws.eta.size()), draws.eta.data());
        d["e"] = py::array_t<double>(static_cast<py::ssize_t>(draws.e.size()), draws.e.data());
        d["collisions"] = draws.collisions;
        return d;
      },
      py::arg("chain"), py::arg("temperature"), py::arg("samples") = 100, py::arg("seed") = 1,
      py::arg("wall") = "hard", py::arg("zeta") = 0.0, py::arg("velocity") = 1.0,
      py::arg("solver") = "auto",
      R"(Thermal draws (seeds seed .. seed + samples - 1, samples from 1 to 10**6) of a chain
hitting a hard or soft wall, interruptible by Ctrl-C (KeyboardInterrupt):
a dict of the summary (eta_mean, eta_std, eta_quantiles at 5/25/50/75/95 %, velocity_ratio_mean,
p_eta_above_1, tasaki_ratio) and the draws (eta, e, collisions).

>>> d = restitution.thermal_samples(restitution.homogeneous(10), temperature=1.0, samples=50)
>>> d["samples"], d["eta"].shape
(50, (50,))
)");
}

}  // namespace restitution::python

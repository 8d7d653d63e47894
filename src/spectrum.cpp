#include "restitution/spectrum.hpp"

#include <lapacke.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "engine/accurate_trig.hpp"
#include "engine/scaling.hpp"
#include "engine/sturm_laguerre.hpp"
#include "engine/threads.hpp"
#include "restitution/errors.hpp"

// LAPACK's twisted-factorisation kernel (auxiliary routine, exported by liblapack; no LAPACKE
// wrapper exists). Computes z with z_r = 1 solving (L D L^T - lambda I) z = gamma_r e_r.
extern "C" void dlar1v_(const int* n, const int* b1, const int* bn, const double* lambda,
                        const double* d, const double* l, const double* ld, const double* lld,
                        const double* pivmin, const double* gaptol, double* z, const int* wantnc,
                        int* negcnt, double* ztz, double* mingma, int* r, int* isuppz,
                        double* nrminv, double* resid, double* rqcorr, double* work);

namespace restitution {
namespace {

using namespace engine;

// The bidiagonal factor: diagonal b_i = sqrt(k_i / m_i) (b_n = 0 pads L to n x n), superdiagonal
// c_i = sqrt(k_i / m_{i+1}). Signs do not change singular values.
struct Bidiagonal {
  std::vector<double> diagonal, superdiagonal;
};

Bidiagonal bidiagonal_factor(const Chain& chain) {
  const std::size_t n = chain.size();
  Bidiagonal b;
  b.diagonal.assign(n, 0.0);
  b.superdiagonal.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    b.diagonal[i] = std::sqrt(chain.springs[i] / chain.masses[i]);
    b.superdiagonal[i] = std::sqrt(chain.springs[i] / chain.masses[i + 1]);
  }
  return b;
}

// Scales the computed g_j so that sum_j g_j^2 = 1 exactly as in exact arithmetic (completeness
// of the eigenbasis), keeping the first `exact` values (the free chain's c.m. g_1 is exact).
// Energy conservation of the hard-wall map depends on it: each impact changes the energy by
// 2 m_1 v^2 (sum g^2 - 1).
void renormalise(Spectrum& s, std::size_t exact = 1) {
  long double fixed = 0.0L, rest = 0.0L;
  for (std::size_t j = 0; j < s.size(); ++j)
    (j < exact ? fixed : rest) += static_cast<long double>(s.g[j]) * s.g[j];
  s.completeness_error = static_cast<double>(fixed + rest - 1.0L);
  // Where two modes are closer than rounding can separate (a chain cut nearly in two by a
  // very weak spring: 1e-10 in the middle of homogeneous(200) gives 6e-6 here, with both
  // solvers), their g_j are not determined by the double-precision chain: an input outside what
  // the method can answer, not an internal error.
  if (!(std::abs(s.completeness_error) < 1e-8)) {
    char value[32];
    std::snprintf(value, sizeof value, "%.1e", s.completeness_error);
    throw InputError("chain", std::string("modes closer than rounding (a nearly decoupled "
                                          "chain?) leave g_j undetermined: sum g_j^2 - 1 = ") +
                                  value + ", limit 1e-8");
  }
  if (rest > 0.0L) {
    const double factor = static_cast<double>(std::sqrt((1.0L - fixed) / rest));
    for (std::size_t j = exact; j < s.size(); ++j) s.g[j] *= factor;
  }
}

// A tridiagonal T = L D L^T (L unit lower bidiagonal) in the form LAPACK's dlar1v takes.
struct Factored {
  std::vector<double> d, l, ld, lld;  // D_i, L_i, L_i D_i, L_i^2 D_i
  double pivmin = DBL_MIN;            // smallest pivot dlar1v may use (as LAPACK's dlarre sets it)
  explicit Factored(std::size_t n) : d(n), l(n, 0.0), ld(n, 0.0), lld(n, 0.0) {}

  // |z_index| / |z| for every lambda_j, j in [first, n): independent solves, so they run on
  // OpenMP threads (each with its own workspace); the results do not depend on the threads.
  void components(const std::vector<double>& omega, std::size_t first, std::size_t index,
                  std::vector<double>& out) {
    const std::size_t n = omega.size();
    double max_off = 0.0;
    for (double x : ld) max_off = std::max(max_off, std::abs(x));
    pivmin = DBL_MIN * std::max(1.0, max_off * max_off);
#pragma omp parallel num_threads(engine::loop_threads())
    {
      std::vector<double> z(d.size()), work(4 * d.size());
#pragma omp for schedule(dynamic, 64)
      for (std::size_t j = first; j < n; ++j)
        out[j] = component(omega[j] * omega[j], index, z, work);
    }
  }

  // |z_index| / |z| for the eigenvector of T at eigenvalue lambda: dlar1v solves
  // (T - lambda) z = gamma_r e_r with the twist r where the vector is large, propagating outward
  // with relatively accurate differential transforms, so small entries keep their digits.
  double component(double lambda, std::size_t index, std::vector<double>& z,
                   std::vector<double>& work) const {
    const int n = static_cast<int>(d.size()), one = 1, wantnc = 0;
    const double gaptol = 0.0;  // keep every entry: we want z at `index` even where it is tiny
    int negcnt = 0, twist = 0, isuppz[2];
    double ztz = 0, mingma = 0, nrminv = 0, resid = 0, rqcorr = 0;
    dlar1v_(&n, &one, &n, &lambda, d.data(), l.data(), ld.data(), lld.data(), &pivmin, &gaptol,
            z.data(), &wantnc, &negcnt, &ztz, &mingma, &twist, isuppz, &nrminv, &resid, &rqcorr,
            work.data());
    return std::abs(z[index]) / std::sqrt(ztz);
  }
};

// L^T L = L_u D L_u^T with D_i = b_i^2, L_u,i = c_i / b_i (unit lower bidiagonal), so
// L_u D = b_i c_i and L_u^2 D = c_i^2 are formed without any division or cancellation.
Factored free_chain_factored(const Bidiagonal& b) {
  const std::size_t n = b.diagonal.size();
  Factored f(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    f.d[i] = b.diagonal[i] * b.diagonal[i];
    f.l[i] = b.superdiagonal[i] / b.diagonal[i];
    f.ld[i] = b.diagonal[i] * b.superdiagonal[i];
    f.lld[i] = b.superdiagonal[i] * b.superdiagonal[i];
  }
  f.d[n - 1] = 0.0;  // the zero pad: L^T L is singular (the c.m. mode)
  return f;
}

// Reversing the particle order turns L'^T L' = U U^T into L D L^T with D_p = d_{n-1-p}^2 and
// L_p = e_{n-1-p} / d_{n-1-p}; particle 1 is then the last index.
Factored wall_factored(const std::vector<double>& diagonal, const std::vector<double>& sub) {
  const std::size_t n = diagonal.size();
  Factored f(n);
  for (std::size_t p = 0; p < n; ++p) {
    const std::size_t i = n - 1 - p;
    f.d[p] = diagonal[i] * diagonal[i];
    if (p + 1 < n) {
      f.l[p] = sub[i - 1] / diagonal[i];
      f.ld[p] = sub[i - 1] * diagonal[i];
      f.lld[p] = sub[i - 1] * sub[i - 1];
    }
  }
  return f;
}

// The general solver's result as a Spectrum: omega_j = sqrt(lambda_j), g_j = |e_j[1]|.
Spectrum from_roots(const engine::TridiagonalRoots& roots) {
  Spectrum s;
  s.solver = "general";
  s.omega.resize(roots.lambda.size());
  s.g.resize(roots.lambda.size());
  for (std::size_t j = 0; j < s.omega.size(); ++j) {
    s.omega[j] = std::sqrt(roots.lambda[j]);
    s.g[j] = roots.component[j];
  }
  s.long_double_weights = roots.long_double.size();
  s.twisted_weights = roots.twisted.size();
  return s;
}

std::vector<double> singular_values_ascending(char uplo, std::vector<double> diagonal,
                                              std::vector<double> off) {
  double dummy = 0.0;
  const int info =
      LAPACKE_dbdsqr(LAPACK_COL_MAJOR, uplo, static_cast<lapack_int>(diagonal.size()), 0, 0, 0,
                     diagonal.data(), off.data(), &dummy, 1, &dummy, 1, &dummy, 1);
  if (info != 0)
    throw std::runtime_error("spectrum: LAPACK dbdsqr failed, info = " + std::to_string(info));
  std::reverse(diagonal.begin(), diagonal.end());
  return diagonal;
}

Spectrum wall_spectrum_lapack(const std::vector<double>& diagonal, const std::vector<double>& sub) {
  const std::size_t n = diagonal.size();
  Spectrum s;
  s.solver = "lapack";
  s.omega = singular_values_ascending('L', diagonal, sub);
  s.g.resize(n);
  wall_factored(diagonal, sub).components(s.omega, 0, n - 1, s.g);
  renormalise(s, 0);
  return s;
}

}  // namespace

static Spectrum closed_form_raw(const Chain& chain) {
  validate(chain);
  if (!chain.homogeneous()) {
    throw InputError(
        "solver", "the closed-form spectrum needs a homogeneous chain (equal masses and springs)");
  }
  const std::size_t n = chain.size();
  const double scale = 2.0 * std::sqrt(chain.springs.front() / chain.masses.front());
  const double dn = static_cast<double>(n);
  Spectrum s;
  s.solver = "closed-form";
  s.omega.resize(n);
  s.g.resize(n);
  s.omega[0] = 0.0;
  s.g[0] = 1.0 / std::sqrt(dn);
  const double weight = std::sqrt(2.0 / dn);
#if defined(__FMA__)
  // omega_q = scale sin x_q, g_q = sqrt(2/n) cos x_q, x_q = (pi/2)(q/n), without libm: q/n as a
  // double-double (its remainder q - t n is exact by FMA), times pi/2 as a double-double, then
  // cos_sin_dd (~1e-21), and one rounding of each product. So omega_q and g_q are correctly
  // rounded up to the roundings of scale and sqrt(2/n) (tests/test_spectrum.cpp). cos of a
  // rounded angle would lose the small g_q near the top of the band (cos x_q -> 0; the error it
  // made: docs/accuracy.md). In SIMD lanes, and no first call into libm.
  constexpr DD<double> half_pi{0x1.921fb54442d18p+0, 0x1.1a62633145c07p-54};
  double* const omega = s.omega.data();
  double* const g = s.g.data();
#pragma omp simd
  for (std::size_t q = 1; q < n; ++q) {
    const double qd = static_cast<double>(q);
    const double t = qd / dn;
    const DD<double> x = half_pi * DD<double>{t, -fms(t, dn, qd) / dn};
    double ch, cl, sh, sl;
    cos_sin_dd(x, ch, cl, sh, sl);
    omega[q] = std::fma(scale, sh, scale * sl);
    g[q] = std::fma(weight, ch, weight * cl);
  }
#else
  // cos x_q as sin(pi/2 - x_q), the complementary angle formed exactly from n - q.
  for (std::size_t q = 1; q < n; ++q) {
    const double angle = std::numbers::pi * static_cast<double>(q) / (2.0 * dn);
    const double complement = std::numbers::pi * static_cast<double>(n - q) / (2.0 * dn);
    s.omega[q] = scale * std::sin(angle);
    s.g[q] = weight * std::sin(complement);
  }
#endif
  return s;
}

static Spectrum lapack_raw(const Chain& chain) {
  validate(chain);
  const std::size_t n = chain.size();
  const Bidiagonal b = bidiagonal_factor(chain);
  Spectrum s;
  s.solver = "lapack";
  // Singular values of the padded upper bidiagonal (no vectors requested: dqds, dlasq1).
  s.omega = singular_values_ascending('U', b.diagonal, b.superdiagonal);
  s.omega[0] = 0.0;  // the c.m. mode: exactly zero (the padded row), computed as ~0
  s.g.assign(n, 0.0);
  s.g[0] = std::sqrt(chain.masses[0] / chain.total_mass());
  free_chain_factored(b).components(s.omega, 1, 0, s.g);
  renormalise(s);
  return s;
}

static Spectrum general_raw(const Chain& chain, const SpectrumProgress& progress) {
  validate(chain);
  const std::size_t n = chain.size();
  const Bidiagonal b = bidiagonal_factor(chain);
  // L^T L = L_u D L_u^T, D_i = b_i^2 (D_{n-1} = 0, the c.m. mode), L_u,i^2 D_i = c_i^2. Swept
  // from the far end toward particle 1 (LAPACK's progressive qd transform, as in dlar1v):
  // D-_i = c_i^2 + p_{i+1}, p_i = p_{i+1} b_i^2 / D-_i - x, gamma_1 = p_1.
  engine::PivotRecurrence f;
  f.a.resize(n - 1);
  f.b.resize(n - 1);
  for (std::size_t t = 0; t + 1 < n; ++t) {
    const std::size_t i = n - 2 - t;
    f.a[t] = b.superdiagonal[i] * b.superdiagonal[i];
    f.b[t] = b.diagonal[i] * b.diagonal[i];
  }
  Spectrum s = from_roots(engine::tridiagonal_roots(f, 1, progress));
  s.omega[0] = 0.0;  // the c.m. mode, exactly
  s.g[0] = std::sqrt(chain.masses[0] / chain.total_mass());
  renormalise(s);
  return s;
}

// D' = L'^T L', L' lower bidiagonal: row 0 the wall spring, row i spring i-1: diagonal
// d_0 = sqrt(zeta / m_1), d_i = sqrt(k_{i-1} / m_i); subdiagonal e_i = sqrt(k_{i-1} / m_{i-1}).
static Spectrum wall_raw(const Chain& chain, double zeta, SpectrumSolver solver,
                         const SpectrumProgress& progress) {
  validate(chain);
  require_positive(zeta, "zeta");
  if (solver == SpectrumSolver::closed_form)
    throw InputError("solver", "the wall spectrum has no closed form; use general or lapack");
  const std::size_t n = chain.size();
  std::vector<double> diagonal(n), sub(n - 1);
  diagonal[0] = std::sqrt(zeta / chain.masses[0]);
  for (std::size_t i = 1; i < n; ++i) {
    diagonal[i] = std::sqrt(chain.springs[i - 1] / chain.masses[i]);
    sub[i - 1] = std::sqrt(chain.springs[i - 1] / chain.masses[i - 1]);
  }
  if (solver == SpectrumSolver::lapack) return wall_spectrum_lapack(diagonal, sub);
  // In the reversed particle order L'^T L' = U U^T is L D L^T with D_p = d_{n-1-p}^2 and
  // L_p^2 D_p = e_{n-1-p}^2; particle 1 is the last index, reached by the forward (stationary
  // qd) sweep: D+_p = D_p + s_p, s_{p+1} = s_p L_p^2 D_p / D+_p - x, gamma = D_{n-1} + s_{n-1}.
  engine::PivotRecurrence f;
  f.a.resize(n - 1);
  f.b.resize(n - 1);
  for (std::size_t t = 0; t + 1 < n; ++t) {
    f.a[t] = diagonal[n - 1 - t] * diagonal[n - 1 - t];
    f.b[t] = sub[n - 2 - t] * sub[n - 2 - t];
  }
  f.end = diagonal[0] * diagonal[0];
  Spectrum s = from_roots(engine::tridiagonal_roots(f, 0, progress));
  renormalise(s, 0);
  return s;
}

Spectrum spectrum(const Chain& chain, SpectrumSolver solver, const SpectrumProgress& progress) {
  switch (solver) {
    case SpectrumSolver::closed_form:
      return closed_form_spectrum(chain);
    case SpectrumSolver::general:
      return general_spectrum(chain, progress);
    case SpectrumSolver::lapack:
      return lapack_spectrum(chain);
    case SpectrumSolver::automatic:
      break;
  }
  return chain.homogeneous() ? closed_form_spectrum(chain) : general_spectrum(chain, progress);
}

static NormalModes normal_modes_raw(const Chain& chain) {
  validate(chain);
  const std::size_t n = chain.size();
  if (n > max_normal_modes_size) {
    throw InputError("n", "full eigenvectors (trajectories) are limited to n <= " +
                              std::to_string(max_normal_modes_size) + ", got " + std::to_string(n));
  }
  // D = M^-1/2 K M^-1/2: tridiagonal, diagonal (k_{i-1} + k_i) / m_i, off-diagonal -k_i / sqrt(m_i
  // m_{i+1}).
  std::vector<double> diag(n), off(n > 1 ? n - 1 : 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double left = i > 0 ? chain.springs[i - 1] : 0.0;
    const double right = i + 1 < n ? chain.springs[i] : 0.0;
    diag[i] = (left + right) / chain.masses[i];
    if (i + 1 < n) off[i] = -chain.springs[i] / std::sqrt(chain.masses[i] * chain.masses[i + 1]);
  }
  NormalModes modes;
  modes.n = n;
  modes.vectors.assign(n * n, 0.0);
  const int info = LAPACKE_dstevd(LAPACK_COL_MAJOR, 'V', static_cast<lapack_int>(n), diag.data(),
                                  off.data(), modes.vectors.data(), static_cast<lapack_int>(n));
  if (info != 0)
    throw std::runtime_error("normal modes: LAPACK dstevd failed, info = " + std::to_string(info));
  modes.omega.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    modes.omega[j] = j == 0 ? 0.0 : std::sqrt(std::max(diag[j], 0.0));
    if (modes.vectors[j * n] < 0.0) {
      for (std::size_t i = 0; i < n; ++i) modes.vectors[j * n + i] = -modes.vectors[j * n + i];
    }
  }
  return modes;
}

static double highest_frequency_raw(const Chain& chain, double zeta) {
  validate(chain);
  const std::size_t n = chain.size();
  std::vector<double> diag(n), off(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double left = i > 0 ? chain.springs[i - 1] : (zeta > 0 ? zeta : 0.0);
    const double right = i + 1 < n ? chain.springs[i] : 0.0;
    diag[i] = (left + right) / chain.masses[i];
    if (i + 1 < n) off[i] = -chain.springs[i] / std::sqrt(chain.masses[i] * chain.masses[i + 1]);
  }
  lapack_int found = 0, blocks = 0, info = 0;
  std::vector<double> w(n);
  std::vector<lapack_int> block(n), split(n);
  const lapack_int top = static_cast<lapack_int>(n);
  info = LAPACKE_dstebz('I', 'E', top, 0.0, 0.0, top, top, 0.0, diag.data(), off.data(), &found,
                        &blocks, w.data(), block.data(), split.data());
  if (info != 0 || found != 1 || !(w[0] >= 0.0))
    throw std::runtime_error("highest_frequency: LAPACK dstebz failed, info = " +
                             std::to_string(info));
  return std::sqrt(w[0]);
}

// ---- in the caller's units: extreme springs or masses are scaled by powers of two first
// (engine/scaling.hpp), the frequencies scaled back exactly ----

namespace {

// omega in the caller's units: the scaled run's times the exact factor, which must stay finite.
void unscale_frequencies(std::vector<double>& omega, const engine::Scaling& s) {
  const double f = s.frequency();
  for (double& w : omega) {
    w *= f;
    if (!std::isfinite(w)) {
      throw InputError("springs", "give frequencies beyond the range of double precision");
    }
  }
}

}  // namespace

Spectrum closed_form_spectrum(const Chain& chain) {
  validate(chain);
  const engine::Scaling s = engine::scaling_for(chain, 1.0);
  if (s.identity()) return closed_form_raw(chain);
  Spectrum out = closed_form_raw(engine::scaled(chain, s));
  unscale_frequencies(out.omega, s);
  return out;
}

Spectrum lapack_spectrum(const Chain& chain) {
  validate(chain);
  const engine::Scaling s = engine::scaling_for(chain, 1.0);
  if (s.identity()) return lapack_raw(chain);
  Spectrum out = lapack_raw(engine::scaled(chain, s));
  unscale_frequencies(out.omega, s);
  return out;
}

Spectrum general_spectrum(const Chain& chain, const SpectrumProgress& progress) {
  validate(chain);
  const engine::Scaling s = engine::scaling_for(chain, 1.0);
  if (s.identity()) return general_raw(chain, progress);
  Spectrum out = general_raw(engine::scaled(chain, s), progress);
  unscale_frequencies(out.omega, s);
  return out;
}

Spectrum wall_spectrum(const Chain& chain, double zeta, SpectrumSolver solver,
                       const SpectrumProgress& progress) {
  validate(chain);
  require_positive(zeta, "zeta");
  const engine::Scaling s = engine::scaling_for(chain, 1.0, zeta);
  if (s.identity()) return wall_raw(chain, zeta, solver, progress);
  Spectrum out =
      wall_raw(engine::scaled(chain, s), std::ldexp(zeta, s.spring_exp), solver, progress);
  unscale_frequencies(out.omega, s);
  return out;
}

namespace {

// The identities of check_spectrum() hold to 4e-13 relative at worst (measured over the three
// solvers, n up to 3 10^4, homogeneous, cushioned down to ratio 1e-6, disordered and extreme-unit
// chains): sums of positive terms carry their terms' relative errors (omega_j: 1e-15; g_j:
// docs/accuracy.md), not more. 1e-9 leaves rounding far below it, and another chain far above.
constexpr long double spectrum_tolerance = 1e-9L;

struct Identity {
  const char* what;
  long double from_spectrum, from_chain;
};

}  // namespace

void check_spectrum(const Chain& chain, const Spectrum& spectrum) {
  validate(chain);
  const std::size_t n = chain.size();
  const auto reject = [](const std::string& why) {
    throw InputError("spectrum", "does not belong to this chain: " + why);
  };
  if (spectrum.omega.size() != n || spectrum.g.size() != n)
    reject(std::to_string(spectrum.omega.size()) + " frequencies and " +
           std::to_string(spectrum.g.size()) + " weights for " + std::to_string(n) + " particles");
  if (spectrum.omega[0] != 0.0) reject("omega_1 is not 0 (the c.m. mode)");
  for (std::size_t j = 0; j < n; ++j) {
    const double w = spectrum.omega[j], g = spectrum.g[j];
    if (!(std::isfinite(w) && (j == 0 || w >= spectrum.omega[j - 1])))
      reject("omega is not finite and ascending at j = " + std::to_string(j + 1));
    if (!(std::isfinite(g) && g >= 0.0))
      reject("g is not finite and >= 0 at j = " + std::to_string(j + 1));
  }
  // Long double: omega_j^2 and k / m of extreme units (k and m each up to 1e60 apart, anywhere
  // in double's range) neither overflow nor underflow.
  using W = long double;
  W trace = 0, total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const W left = i > 0 ? chain.springs[i - 1] : 0.0, right = i + 1 < n ? chain.springs[i] : 0.0;
    trace += (left + right) / chain.masses[i];
    total += chain.masses[i];
  }
  W compliance = 0, suffix = 0;  // summed from the far end: S_{i+1} without cancellation
  for (std::size_t i = n - 1; i-- > 0;) {
    suffix += chain.masses[i + 1];
    const W tail = suffix / total;
    compliance += tail * tail / chain.springs[i];
  }
  compliance *= chain.masses[0];
  W sum_lambda = 0, first_moment = 0, inverse_moment = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const W w = spectrum.omega[j], g2 = static_cast<W>(spectrum.g[j]) * spectrum.g[j];
    sum_lambda += w * w;
    first_moment += g2 * w * w;
    if (j > 0) inverse_moment += g2 / (w * w);
  }
  const W g1 = spectrum.g[0];
  const Identity identities[] = {
      {"sum omega_j^2 (trace of M^-1 K)", sum_lambda, trace},
      {"sum g_j^2 omega_j^2 (k_1 / m_1)", first_moment,
       static_cast<W>(chain.springs[0]) / chain.masses[0]},
      {"sum g_j^2 / omega_j^2 (the compliance of particle 1)", inverse_moment, compliance},
      {"g_1^2 (m_1 / M)", g1 * g1, chain.masses[0] / total},
  };
  for (const Identity& id : identities) {
    const W gap = std::fabs(id.from_spectrum - id.from_chain);
    if (!(gap <= spectrum_tolerance * id.from_chain)) {
      reject(std::string(id.what) + " is " + format_number(static_cast<double>(id.from_spectrum)) +
             " where the chain gives " + format_number(static_cast<double>(id.from_chain)));
    }
  }
}

NormalModes normal_modes(const Chain& chain) {
  validate(chain);
  const engine::Scaling s = engine::scaling_for(chain, 1.0);
  if (s.identity()) return normal_modes_raw(chain);
  NormalModes out = normal_modes_raw(engine::scaled(chain, s));
  unscale_frequencies(out.omega, s);
  return out;
}

double highest_frequency(const Chain& chain, double zeta) {
  validate(chain);
  const engine::Scaling s = engine::scaling_for(chain, 1.0, zeta);
  if (s.identity()) return highest_frequency_raw(chain, zeta);
  return highest_frequency_raw(engine::scaled(chain, s), std::ldexp(zeta, s.spring_exp)) *
         s.frequency();
}

}  // namespace restitution

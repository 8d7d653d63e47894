// The convolution engine of the hard wall (docs/numerics.md, "A sub-quadratic hard wall").
//
// Particle 1 between impacts is one scalar causal recursion,
//   x_1(t) = Y + V (t - t_ref) + F(t),   F(t) = sum_{t_q < t} J_q G(t - t_q),
// with the c.m. part (Y, V: every impulse's J_q / M) kept exactly and G the internal impulse
// response G(t) = sum_{j>=1} g_j^2 sin(omega_j t) / (m_1 omega_j): band-limited to omega_max.
// Each impulse is spread onto the grid s_k = k h, h = pi / (sigma omega_max), by the windowed
// sinc psi (sinc_kernel.hpp): F(t) = sum_k a_k G(t - k h) for every t after the impulses. Cells
// no future impulse can reach (k h < certified time - W h) go into the relaxed convolution
// (relaxed_convolution.hpp), which gives F_m = F(m h) from them; the few cells still open are
// summed directly. F(t) and its derivatives at any t come back from F_m by psi, psi', psi''.
// The search is first_return.hpp's, with the approximation's error bounds in the jet:
//
//   |error of y^(r)| <= S_J (delta_0 C_r + delta_r omega_max^r C_0 + delta_N Psi_r C_0),
//
// S_J = sum_q J_q, C_r = sum_{j>=1} g_j^2 omega_j^(r-1) / m_1, delta_r the kernel's measured
// tone errors (spreading: delta_0 on each mode's amplitude; interpolation: delta_r on F's
// tones, whose amplitudes sum to at most S_J C_0), delta_N the kernel samples' bound relative to
// C_0 (nufft.hpp) and Psi_r = sum |psi^(r)| over the 2W weights times sum |psi| of one
// spreading. Worst case over every phase: a certificate, not an estimate of the error. The
// internal energy E = M (v_c^2 - V^2) / 2 is exact from the energy's conservation, so
// |y'''| <= omega_max sqrt(2 E k_1) / m_1 and the end bound R = sqrt(2 E sum g_j^2 /
// (m_1 omega_j^2)) need no modes. Cost per impact O(W^2); per grid cell O(log^2 N).
#include "engine/convolution_engine.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "engine/chunked_series.hpp"
#include "engine/first_return.hpp"
#include "engine/hard_wall_engines.hpp"
#include "engine/hard_wall_run.hpp"
#include "engine/impact_loop.hpp"
#include "engine/nufft.hpp"
#include "engine/relaxed_convolution.hpp"
#include "engine/response_samples.hpp"
#include "engine/sinc_kernel.hpp"
#include "restitution/errors.hpp"

namespace restitution::engine {
namespace {

// Marks the convolution engine's state in a checkpoint (0xC0DE: the layout before the outputs
// were kept from the current cell only).
constexpr std::uint32_t state_marker = 0xC0DFu;

class ConvolutionView final : public State {
 public:
  ConvolutionView(std::size_t n, const long double& time, const long double& y,
                  const long double& v, const double& energy)
      : n_(n), time_(time), y_(y), v_(v), energy_(energy) {}
  double time() const noexcept override { return static_cast<double>(time_); }
  std::size_t size() const noexcept override { return n_; }
  double cm_position() const noexcept override { return static_cast<double>(y_); }
  double cm_velocity() const noexcept override { return static_cast<double>(v_); }
  double internal_energy() const noexcept override { return energy_; }
  std::span<const double> omega() const noexcept override { return omega_; }
  std::complex<double> amplitude(std::size_t j) const noexcept override {
    return j < amplitudes_.size() ? amplitudes_[j] : std::complex<double>{};
  }
  double mode_energy(std::size_t j) const noexcept override {
    if (j == 0) return 0.5 * mass_ * static_cast<double>(v_ * v_);
    return j < amplitudes_.size() ? 0.5 * std::norm(amplitudes_[j]) : 0.0;
  }
  // The modes at the end (on_finish), from the impulse train's grid.
  void set_modes(std::span<const double> omega, std::vector<std::complex<double>> amplitudes,
                 double mass) {
    omega_ = omega;
    amplitudes_ = std::move(amplitudes);
    mass_ = mass;
  }

 private:
  std::size_t n_;
  const long double &time_, &y_, &v_;
  const double& energy_;
  std::span<const double> omega_;
  std::vector<std::complex<double>> amplitudes_;
  double mass_ = 0;
};

}  // namespace

ConvolutionGrid convolution_grid(const Spectrum& spectrum) {
  ConvolutionGrid g;
  g.omega_max = spectrum.omega.back();
  g.h = std::numbers::pi / (g.sigma * g.omega_max);
  return g;
}

HardWallResult convolution_engine(const Chain& chain, const Spectrum& spectrum,
                                  const HardWallOptions& opt, Observer* observer,
                                  const CheckpointHeader& header, CheckpointReader* resume) {
  const std::size_t n = chain.size();
  const double m1 = chain.masses.front(), k1 = chain.springs.empty() ? 0.0 : chain.springs.front();
  const double M = chain.total_mass(), vc = opt.velocity;
  HardWallResult result;
  if (n < 2) throw InputError("n", "the convolution engine needs n >= 2");
  const ConvolutionGrid grid = convolution_grid(spectrum);
  const int W = grid.half_width;
  const double h = grid.h;
  const SincKernel psi(h, W, grid.sigma);
  static const SincKernel::ToneErrors tones = [&] {
    // The tone errors depend on W and sigma only (h scales out): measured once per process.
    return SincKernel(1.0, W, grid.sigma).tone_errors();
  }();
  const ResponseModes modes(chain, spectrum, h);
  // The sums C_r of the error bounds, the end bound's sum and |y'''|'s factor.
  double C[3] = {0, 0, 0}, reach_sum = 0;
  for (std::size_t j = 1; j < n; ++j) {
    const double w = spectrum.omega[j], g2 = spectrum.g[j] * spectrum.g[j] / m1;
    C[0] += g2 / w;
    C[1] += g2;
    C[2] += g2 * w;
    reach_sum += g2 / (w * w);
  }
  const double wmax = grid.omega_max;
  const std::size_t lookahead = static_cast<std::size_t>(2 * W + 8);
  RelaxedConvolution conv(lookahead, 64,
                          [&](std::size_t first, std::span<double> value, std::span<double> slope) {
                            response_pair_samples(modes, first, value, slope);
                          });
  // The kernels at short lags (the open cells' direct sums): G odd, G' even.
  constexpr std::size_t short_lags = 4096;
  std::vector<double> near[2];
  double b_max[2] = {0, 0};
  for (int c = 0; c < 2; ++c) {
    near[c].resize(short_lags);
    for (std::size_t d = 0; d < short_lags; ++d) {
      near[c][d] = conv.kernel(c, d);
      b_max[c] = std::max(b_max[c], std::abs(near[c][d]));
    }
  }

  // The state. Grid time sigma = s / h with s = t + origin: the first impulse's cells start at 2.
  const long long origin_cells = W + 1;
  std::vector<double> open;  // cells K, K+1, ... not yet final (K = conv.pushed())
  long long ref_cell = origin_cells;
  double ref_frac = 0;  // sigma at t_ref = ref_cell + ref_frac
  long double time = 0, Y = 0, V = -static_cast<long double>(vc);
  double sum_j = 0;     // S_J
  double internal = 0;  // E, from energy conservation
  double tau = 0, speed = vc, impulse = 0;
  double energy_start = 0.5 * M * vc * vc;
  std::size_t evaluations = 0;

  // A state the engine's invariants do not hold for (grid times beyond the grid, impulses
  // behind cells already final): in a fresh run a logic error; in a resumed one the
  // checkpoint's, which read_header and the checks below cannot all foresee.
  const auto inconsistent = [&](const char* what) {
    if (resume != nullptr) resume->invalid(std::string("the saved state leads to ") + what);
    throw std::logic_error(std::string("convolution engine: ") + what);
  };
  // Open cells' contributions to F_m and F'_m, cached until the open cells change.
  struct Cached {
    double value = 0, slope = 0;
    bool valid = false;
  };
  std::vector<Cached> cache;
  std::size_t cache_base = 0;
  const auto invalidate = [&] {
    cache_base = conv.pushed();
    cache.assign(open.size() + 2 * lookahead, Cached{});
  };
  struct Field {
    double value, slope;
  };
  const auto far_field = [&](std::size_t m) {
    // (cache_base = K: a cell before it is final, one a lookahead past it not yet complete.)
    if (m < cache_base || m - cache_base >= lookahead)
      inconsistent("a grid time outside the open cells");
    const std::size_t at = m - cache_base;
    if (at >= cache.size()) cache.resize(at + 1);
    Cached& c = cache[at];
    if (!c.valid) {
      // Cell K + i is at lag d = base - i: G odd, G' even.
      const long long base = static_cast<long long>(m) - static_cast<long long>(conv.pushed());
      const long long count = static_cast<long long>(open.size());
      if (base + 1 >= static_cast<long long>(short_lags) ||
          count - base >= static_cast<long long>(short_lags))
        throw std::logic_error("convolution engine: open cells too far");
      const double* a = open.data();
      double v = 0, sl = 0;
      const long long split_at = std::min(count, base + 1);  // cells with d >= 0
      for (long long i = 0; i < split_at; ++i) {
        const std::size_t d = static_cast<std::size_t>(base - i);
        v += a[i] * near[0][d];
        sl += a[i] * near[1][d];
      }
      for (long long i = std::max(split_at, 0LL); i < count; ++i) {
        const std::size_t d = static_cast<std::size_t>(i - base);
        v -= a[i] * near[0][d];
        sl += a[i] * near[1][d];
      }
      c = Cached{v, sl, true};
    }
    return Field{conv.output(0, m) + c.value, conv.output(1, m) + c.slope};
  };
  // Pushes the cells no impulse at grid time >= cell can reach.
  const auto certify = [&](long long cell) {
    const long long final_cells = cell - W + 1;
    bool moved = false;
    std::size_t taken = 0;
    while (static_cast<long long>(conv.pushed()) < final_cells) {
      conv.push(taken < open.size() ? open[taken] : 0.0);
      ++taken;
      moved = true;
    }
    open.erase(open.begin(), open.begin() + static_cast<long>(std::min(taken, open.size())));
    if (moved) invalidate();
  };
  std::vector<double> w0(psi.count()), w1(psi.count());
  const auto split = [&](double t_after_ref, long long& cell, double& frac) {
    const double x = ref_frac + t_after_ref / h;
    if (!(std::abs(x) < 0x1p50)) inconsistent("a time off the grid");
    const double whole = std::floor(x);
    cell = ref_cell + static_cast<long long>(whole);
    frac = x - whole;
  };
  const double psi_spread = [&] {  // max over u of sum |psi| of one spreading
    double m = 0;
    for (int i = 0; i < 16; ++i) {
      psi.weights(i / 16.0, w0.data(), nullptr, nullptr);
      double sum = 0;
      for (double x : w0) sum += std::abs(x);
      m = std::max(m, sum);
    }
    return m;
  }();
  constexpr double kernel_bound = 1e-13;  // delta_N (response_samples.hpp)
  // y = Y + V t + F(t), y' = V + F'(t) and y'' = F''(t), F and F' interpolated from their own
  // grids: F' from G' samples, never by differentiating F, whose size (~ sum_q J_q, growing with
  // t) would cost its rounding times omega_max in every speed.
  const auto jet_at = [&](double t) {
    long long cell;
    double frac;
    split(t, cell, frac);
    psi.weights(frac, w0.data(), w1.data(), nullptr);
    Jet<double> jet;
    double s0 = 0, s1 = 0, s2 = 0, l0 = 0, l1 = 0;
    for (int p = -W + 1; p <= W; ++p) {
      const std::size_t at = static_cast<std::size_t>(p + W - 1);
      const Field f = far_field(static_cast<std::size_t>(cell + p));
      jet.y += f.value * w0[at];
      jet.dy += f.slope * w0[at];
      jet.d2y += f.slope * w1[at];
      s0 += std::abs(f.value * w0[at]);
      s1 += std::abs(f.slope * w0[at]);
      s2 += std::abs(f.slope * w1[at]);
      l0 += std::abs(w0[at]);
      l1 += std::abs(w1[at]);
    }
    const long double lin = Y + V * static_cast<long double>(t);
    jet.y += static_cast<double>(lin);
    jet.dy += static_cast<double>(V);
    const double fft0 = sum_j * psi_spread * b_max[0], fft1 = sum_j * psi_spread * b_max[1];
    jet.scale0 =
        s0 + std::abs(static_cast<double>(Y)) + std::abs(static_cast<double>(V) * t) + fft0 * l0;
    jet.scale1 = s1 + std::abs(static_cast<double>(V)) + fft1 * l0;
    jet.scale2 = s2 + fft1 * l1;
    const double nufft = kernel_bound * psi_spread;
    jet.err0 = sum_j * C[0] * (2 * tones.delta[0] + nufft * l0);
    jet.err1 = sum_j * C[1] * (2 * tones.delta[0] + nufft * l0);
    jet.err2 = sum_j * (tones.delta[0] * C[2] + tones.delta[1] * wmax * C[1] + C[1] * nufft * l1);
    ++evaluations;
    return jet;
  };

  ConvolutionView view(n, time, Y, V, internal);
  const auto transfer_run = [&](auto& io) {
    io.transfer(ref_cell);
    io.transfer(ref_frac);
    io.transfer(time);
    io.transfer(Y);
    io.transfer(V);
    io.transfer(sum_j);
    io.transfer(internal);
    io.transfer(tau);
    io.transfer(speed);
    io.transfer(impulse);
    io.transfer(energy_start);
    io.transfer(evaluations);
    io.transfer(result.impact_times);
    io.transfer(result.impact_speeds);
    io.transfer(result.grazes);
  };
  // The engine's section: its marker, the inputs and the outputs from the current cell on
  // (written piece by piece), the open cells, the run's own fields.
  const auto save = [&] {
    write_checkpoint(opt.checkpoint, header, [&](CheckpointWriter& w) {
      w.put(state_marker);
      const auto put_series = [&](const ChunkedSeries& series, std::size_t first) {
        w.put(static_cast<std::uint64_t>(series.end() - first));
        series.for_pieces(first, series.end() - first, [&](std::span<const double> p, std::size_t) {
          w.put_values(p.data(), p.size());
        });
      };
      put_series(conv.inputs(), 0);
      for (int c = 0; c < 2; ++c) put_series(conv.outputs(c), conv.pushed());
      w.put(open);
      transfer_run(w);
    });
  };
  if (resume != nullptr) {
    const auto marker = resume->get<std::uint32_t>();
    if (marker == 0xC0DEu)
      resume->invalid("the checkpoint is of an older convolution engine's layout");
    if (marker != state_marker) resume->invalid("the checkpoint is not of the convolution engine");
    std::vector<double> inputs, outputs0, outputs1, cells;
    resume->get(inputs);
    resume->get(outputs0);
    resume->get(outputs1);
    resume->get(cells);
    const CheckpointReader& r = *resume;
    for (const auto* v : {&inputs, &outputs0, &outputs1, &cells})
      r.require_finite(*v, "the saved grid");
    r.require(cells.size() + 2 * static_cast<std::size_t>(W) <= short_lags,
              "the saved grid has more open cells than the engine keeps");
    const double fresh_energy = energy_start;
    transfer_run(*resume);
    require_end(*resume);
    // Magnitudes: a cell holds impulses spread by psi, so |a_k| <= S_J sum |psi|, and an output
    // F_m = sum_k a_k b_{m-k} is at most sum |a_k| times the kernel's bound, C_0 for G and C_1
    // for G' (twice that, for the transforms' rounding). Larger values are not a run's: they
    // would send the search to a return far away, through as many cells.
    r.require(std::isfinite(sum_j) && sum_j >= 0, "the saved impulses are not finite");
    const double cell_bound = sum_j * psi_spread * (1 + 1e-9);
    r.require_within(inputs, cell_bound, "the saved grid's cells");
    r.require_within(cells, cell_bound, "the saved grid's open cells");
    r.require_within(outputs0, 2 * cell_bound * C[0], "the saved outputs");
    r.require_within(outputs1, 2 * cell_bound * C[1], "the saved outputs");
    conv.restore(inputs, outputs0, outputs1);
    open = std::move(cells);
    check_impacts(r, result.impact_times, result.impact_speeds, opt.max_impacts);
    r.require(result.impact_times.empty() ? time == 0
                                          : static_cast<double>(time) == result.impact_times.back(),
              "the saved clock is not at the last impact");
    r.require(std::abs(energy_start - fresh_energy) <= 1e-12 * fresh_energy,
              "the saved initial energy is not the one its options give");
    // Impulses and the c.m.: S_J is the impulse (the same sums), V = -v_c + S_J / M within
    // rounding, |V| <= v_c by the energy, Y within v_c t of the start.
    r.require(std::isfinite(sum_j) && sum_j >= 0 && sum_j == impulse,
              "the saved impulses do not agree");
    const long double vcl = vc, span = vcl * (1 + 1e-9L);
    r.require(std::abs(V) <= span &&
                  std::abs(V - (-vcl + static_cast<long double>(sum_j) / M)) <= 1e-6L * vcl,
              "the saved c.m. velocity is not the one its impulses give");
    r.require(std::abs(Y) <= span * time + 1e-9L, "the saved c.m. position is out of reach");
    r.require(std::isfinite(internal) && internal >= 0 && internal <= energy_start * (1 + 1e-9),
              "the saved internal energy exceeds the run's");
    r.require(std::isfinite(tau) && tau >= 0 && std::isfinite(speed),
              "the saved next impact is not ahead");
    r.require(evaluations >= result.impact_times.size() || result.impact_times.empty(),
              "the saved evaluation count is below the impacts");
    // The grid: the reference cell at the clock (sigma = origin + t / h, to rounding), the open
    // cells from K = pushed() on, the next impulse's cells not yet final.
    const long double sigma = static_cast<long double>(ref_cell) + ref_frac;
    const long double expected = origin_cells + time / static_cast<long double>(h);
    r.require(ref_frac >= 0 && ref_frac < 1 && ref_cell >= origin_cells && ref_cell < (1LL << 50) &&
                  std::abs(sigma - expected) <= 1 + 1e-6L * expected,
              "the saved reference cell is not at the clock");
    r.require(tau / h < 0x1p40, "the saved next impact is off the grid");
    long long next_cell;
    double next_frac;
    split(tau, next_cell, next_frac);
    // (The last impact made its cells before ref_cell - W + 1 final; the next one's first cell
    // is still open. The cells pushed before it are the flight's, at most twice the run so far:
    // a longer claim is a hang, not a flight.)
    const long long K = static_cast<long long>(conv.pushed()), next_first = next_cell - W + 1;
    r.require(K <= next_first && (result.impact_times.empty() ? K == 0 : K >= ref_cell - W + 1) &&
                  next_first - K <= std::max(2 * K, 1LL << 20),
              "the saved grid's final cells do not match the impacts");
  } else if (observer) {
    observer->on_start(view);
  }
  invalidate();
  ImpactLoop loop(observer, opt.max_impacts,
                  opt.checkpoint.empty() ? ImpactLoop::Save() : ImpactLoop::Save(save),
                  opt.checkpoint_every);

  while (true) {
    loop.checkpoint_if_due();
    // The impact at t_ref + tau with speed `speed`: move the reference there, spread J.
    {
      long long cell;
      double frac;
      split(tau, cell, frac);
      certify(cell);
      Y += V * static_cast<long double>(tau);
      ref_cell = cell;
      ref_frac = frac;
      time += tau;
      const double J = 2 * m1 * speed;
      psi.weights(frac, w0.data(), nullptr, nullptr);
      const long long first = cell - W + 1, K = static_cast<long long>(conv.pushed());
      if (first < K ||
          first - K + static_cast<long long>(w0.size()) > static_cast<long long>(short_lags))
        inconsistent("an impulse outside the open cells");
      const std::size_t need = static_cast<std::size_t>(first - K) + w0.size();
      if (open.size() < need) open.resize(need, 0.0);
      for (std::size_t i = 0; i < w0.size(); ++i)
        open[static_cast<std::size_t>(first - K) + i] += J * w0[i];
      invalidate();
      V += static_cast<long double>(J) / static_cast<long double>(M);
      sum_j += J;
      impulse += J;
      const long double e = 0.5L * static_cast<long double>(M) *
                            (static_cast<long double>(vc) - V) * (static_cast<long double>(vc) + V);
      internal = static_cast<double>(std::max(0.0L, e));
      result.impact_times.push_back(static_cast<double>(time));
      result.impact_speeds.push_back(speed);
    }
    const ImpactEvent event{result.impact_times.size(), static_cast<double>(time), speed};
    if (observer) observer->on_impact(event, view);

    Flight<double> flight;
    flight.start = jet_at(0.0);
    // |y'''| of the motion, and of the approximation's error by Bernstein's inequality (band-
    // limited: omega_max^3 times its bound).
    const double e0 = flight.start.err0 +
                      rounding_band * std::numeric_limits<double>::epsilon() * flight.start.scale0;
    flight.bounds.third =
        wmax * std::sqrt(2 * internal * k1) / m1 * (1 + 1e-12) + wmax * wmax * wmax * e0;
    if (V > 0) {
      const double reach = std::sqrt(2 * internal * reach_sum) + flight.start.err0;
      flight.bounds.tau_end =
          receding_time<double, double>(reach, static_cast<double>(Y), static_cast<double>(V));
    }
    const Return<double> next = first_return<double>(
        [&](double t, bool) {
          long long cell;
          double frac;
          split(t, cell, frac);
          certify(cell);  // first_return asks only at points before which no root lies
          return jet_at(t);
        },
        flight.start, flight.bounds, opt.max_passes);
    result.grazes += next.grazes;
    const bool hit = next.outcome == ReturnOutcome::impact;
    if (observer) {
      observer->on_flight(
          view, event.time,
          hit ? static_cast<double>(time + next.tau) : std::numeric_limits<double>::infinity());
    }
    if (loop.search_ended(hit, next.outcome == ReturnOutcome::receded)) break;
    // The local quadratic's root, polished by Newton on y_1 itself: the quadratic is trusted as
    // far as the error bounds allow, which may be wider than y_1's own rounding.
    tau = next.tau;
    speed = next.speed;
    // Two evaluations: a Halley step (cubic convergence from the quadratic's root, whose error is
    // at most the bounds' e0), then a Newton step whose slope is the impact speed.
    for (int it = 0; it < 2; ++it) {
      const Jet<double> j = jet_at(tau);
      if (!(j.dy < 0)) break;
      const double newton = -j.y / j.dy;
      const double step = it == 0 ? newton - 0.5 * j.d2y * newton * newton / j.dy : newton;
      tau += step;
      speed = -(j.dy + j.d2y * step);
    }
    // (Interrupted: saved first, resumable from exactly here.)
    if (loop.interrupted(view) || loop.capped(result.impact_times.size())) break;
  }
  result.stop_reason = loop.reason();
  result.impulse = impulse;
  result.evaluations = evaluations;
  result.passes = evaluations;

  // The modes at the end: C_j = i (g_j / sqrt(m_1)) sum_k a_k e^{i omega_j (s_k - s_ref)},
  // the impulse train's grid in place of its impulses (the same spreading identity).
  // The far field's kernel, outputs and work space are done with: free them before the
  // transform's grid is taken (the peak at 10^8 particles).
  conv.release_work();
  const ChunkedSeries& final_cells = conv.inputs();
  const std::size_t final_count = final_cells.end();
  std::vector<std::complex<double>> amplitudes(n);
  nufft_type2(
      final_count + open.size(),
      [&](std::size_t k) { return k < final_count ? final_cells[k] : open[k - final_count]; },
      modes.xi, std::span<std::complex<double>>(amplitudes.data() + 1, n - 1));
  double modal_energy = 0;
  const double inv_root_m1 = 1 / std::sqrt(m1);
  for (std::size_t j = 1; j < n; ++j) {
    // e^{-i omega_j s_ref}: s_ref = (ref_cell + ref_frac) h, the integer part exactly.
    const std::complex<double> back = std::conj(unit_phase(modes.xi[j - 1], ref_cell)) *
                                      std::polar(1.0, -spectrum.omega[j] * ref_frac * h);
    amplitudes[j] *= std::complex<double>(0, spectrum.g[j] * inv_root_m1) * back;
    modal_energy += 0.5 * std::norm(amplitudes[j]);
  }
  view.set_modes(spectrum.omega, std::move(amplitudes), M);
  const double cm_energy = 0.5 * M * static_cast<double>(V * V);
  internal = modal_energy;
  finish(result, chain, vc, energy_start, cm_energy + modal_energy, modal_energy,
         static_cast<double>(V));
  if (observer) observer->on_finish(view);
  return result;
}

}  // namespace restitution::engine

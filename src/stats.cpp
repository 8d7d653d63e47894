#include "restitution/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>

namespace restitution {

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower =
      *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return (lower + upper) / 2;
}

double quantile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double h = static_cast<double>(values.size() - 1) * std::clamp(p, 0.0, 1.0);
  const std::size_t below = static_cast<std::size_t>(std::floor(h));
  if (below + 1 >= values.size()) return values.back();
  return values[below] + (h - static_cast<double>(below)) * (values[below + 1] - values[below]);
}

Summary summarize(const std::vector<double>& values) {
  Summary s;
  s.count = values.size();
  if (values.empty()) {
    s.mean = s.std = s.sem = s.min = s.max = s.q05 = s.q50 = s.q95 =
        std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  // Two passes: the mean, then the squares about it (no cancellation for a narrow spread).
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.count);
  double squares = 0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.std = s.count > 1 ? std::sqrt(squares / static_cast<double>(s.count - 1))
                      : std::numeric_limits<double>::quiet_NaN();
  s.sem = s.std / std::sqrt(static_cast<double>(s.count));
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  s.q05 = quantile(values, 0.05);
  s.q50 = quantile(values, 0.50);
  s.q95 = quantile(values, 0.95);
  return s;
}

PowerLaw fit_power_law(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t count = x.size();
  const double m = static_cast<double>(count);
  double mean_x = 0, mean_y = 0;
  for (std::size_t i = 0; i < count; ++i) {
    mean_x += std::log(x[i]) / m;
    mean_y += std::log(y[i]) / m;
  }
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double dx = std::log(x[i]) - mean_x;
    sxx += dx * dx;
    sxy += dx * (std::log(y[i]) - mean_y);
  }
  const double slope = sxy / sxx, intercept = mean_y - slope * mean_x;
  double rss = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double r = std::log(y[i]) - intercept - slope * std::log(x[i]);
    rss += r * r;
  }
  const double s2 = count > 2 ? rss / (m - 2) : 0.0;
  const double A = std::exp(intercept);
  // Standard errors of a straight line; A's follows from that of log A (dA = A d log A).
  return {A, -slope, A * std::sqrt(s2 * (1 / m + mean_x * mean_x / sxx)), std::sqrt(s2 / sxx)};
}

PowerLaw fit_power_law_nonlinear(const std::vector<double>& x, const std::vector<double>& y) {
  PowerLaw p = fit_power_law(x, y);
  const std::size_t count = x.size();
  // Normal equations of the linearised residual y - A x^-beta in (A, beta); a step is kept only
  // if it lowers the residual sum, halved otherwise, so the iteration cannot diverge.
  auto rss = [&](double A, double beta) {
    double s = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const double r = y[i] - A * std::pow(x[i], -beta);
      s += r * r;
    }
    return s;
  };
  double jaa = 0, jab = 0, jbb = 0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    double ga = 0, gb = 0;
    jaa = jab = jbb = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const double f = std::pow(x[i], -p.beta), da = f, db = -p.A * f * std::log(x[i]);
      const double r = y[i] - p.A * f;
      jaa += da * da;
      jab += da * db;
      jbb += db * db;
      ga += da * r;
      gb += db * r;
    }
    const double det = jaa * jbb - jab * jab;
    if (!(det > 0)) break;
    double step_a = (jbb * ga - jab * gb) / det, step_b = (jaa * gb - jab * ga) / det;
    const double before = rss(p.A, p.beta);
    while (rss(p.A + step_a, p.beta + step_b) > before && std::abs(step_a) + std::abs(step_b) > 0) {
      step_a /= 2;
      step_b /= 2;
      if (std::abs(step_a) < 1e-300 && std::abs(step_b) < 1e-300) step_a = step_b = 0;
    }
    p.A += step_a;
    p.beta += step_b;
    if (std::abs(step_a) <= 1e-15 * std::abs(p.A) && std::abs(step_b) <= 1e-15) break;
  }
  const double s2 = count > 2 ? rss(p.A, p.beta) / static_cast<double>(count - 2) : 0.0;
  const double det = jaa * jbb - jab * jab;
  p.A_error = det > 0 ? std::sqrt(s2 * jbb / det) : 0.0;
  p.beta_error = det > 0 ? std::sqrt(s2 * jaa / det) : 0.0;
  return p;
}

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) r[order[i]] = static_cast<double>(i);
  return r;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double mean = 0.5 * static_cast<double>(x.size() - 1);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  return sxy / std::sqrt(sxx * syy);
}

// Interior local maxima of a sampled curve: its number of humps ("oscillations from 0 and back").
int count_local_maxima(const std::vector<double>& v) {
  int count = 0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) count += v[i] > v[i - 1] && v[i] >= v[i + 1];
  return count;
}

}  // namespace restitution

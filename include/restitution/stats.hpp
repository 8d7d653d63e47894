#pragma once
// Small statistics shared by the solvers' summaries, `reproduce` and the tests.
#include <cstddef>
#include <vector>

namespace restitution {

// The median (mean of the middle two for an even count); 0 for no values.
double median(std::vector<double> values);

// The p-quantile, 0 <= p <= 1, linear between the order statistics (x_(h) with h = (n-1) p,
// numpy's default); NaN for no values.
double quantile(std::vector<double> values, double p);

// count, mean, sample standard deviation (n - 1), standard error of the mean, min, max and the
// 5, 50 and 95 % quantiles of the values (a sweep's `summary`); std and sem are NaN below 2.
struct Summary {
  std::size_t count = 0;
  double mean = 0, std = 0, sem = 0, min = 0, max = 0, q05 = 0, q50 = 0, q95 = 0;
};
Summary summarize(const std::vector<double>& values);

// y = A x^-beta by least squares in log-log (x, y > 0): the paper's Fig. 1 fit, and the fitted
// convergence orders and exponents of the tests.
// A_error and beta_error are the standard errors of the fit (residual variance times the
// inverse normal matrix); they measure the scatter about the law, not a noise model.
struct PowerLaw {
  double A = 0, beta = 0;
  double A_error = 0, beta_error = 0;
};
PowerLaw fit_power_law(const std::vector<double>& x, const std::vector<double>& y);
// The same law by unweighted least squares on y itself (Gauss-Newton from the log-log fit): it
// weights the largest y most, where the log-log fit weights every relative residual alike.
PowerLaw fit_power_law_nonlinear(const std::vector<double>& x, const std::vector<double>& y);

// The ranks 0..n-1 of the values (ties in input order), and Spearman's rank correlation of x, y.
std::vector<double> ranks(const std::vector<double>& values);
double spearman(const std::vector<double>& x, const std::vector<double>& y);

// Interior local maxima of a sampled curve: its number of humps ("oscillations from 0 and back").
int count_local_maxima(const std::vector<double>& values);

}  // namespace restitution

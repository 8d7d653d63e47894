#pragma once
// Small statistics shared by the solvers' summaries, `reproduce` and the tests.
#include <vector>

namespace restitution {

// The median (mean of the middle two for an even count); 0 for no values.
double median(std::vector<double> values);

// y = A x^-beta by least squares in log-log (x, y > 0): the paper's Fig. 1 fit, and the fitted
// convergence orders and exponents of the tests.
struct PowerLaw {
  double A = 0, beta = 0;
};
PowerLaw fit_power_law(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace restitution

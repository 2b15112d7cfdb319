#ifndef PROXIMA_TEST_SUPPORT_FINITE_DIFFERENCE_H_
#define PROXIMA_TEST_SUPPORT_FINITE_DIFFERENCE_H_

#include <cmath>
#include <functional>
#include <limits>

#include <Eigen/Core>

namespace proxima::testing {

/// Central differences of f: R^n -> R^m at x with relative step h.
inline Eigen::MatrixXd CentralDifference(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    double h) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd jacobian(f0.size(), x.size());
  for (int j = 0; j < x.size(); ++j) {
    const double step = h * std::max(1.0, std::abs(x[j]));
    Eigen::VectorXd plus = x, minus = x;
    plus[j] += step;
    minus[j] -= step;
    jacobian.col(j) = (f(plus) - f(minus)) / (2.0 * step);
  }
  return jacobian;
}

/// Tolerance of a central difference with step h on a function of scale
/// `scale`: truncation O(h^2) plus rounding O(eps / h), with a safety factor.
inline double CentralDifferenceTolerance(double h, double scale) {
  const double eps = std::numeric_limits<double>::epsilon();
  return 10.0 * scale * (h * h + eps / h);
}

}  // namespace proxima::testing

#endif  // PROXIMA_TEST_SUPPORT_FINITE_DIFFERENCE_H_

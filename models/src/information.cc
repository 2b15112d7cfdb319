#include "proxima/models/information.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace proxima {

InformationAnalysis AnalyseInformation(const Eigen::MatrixXd& information,
                                       const FlatDirectionRule& rule) {
  const int n = static_cast<int>(information.rows());
  InformationAnalysis a;
  a.covariance = Eigen::MatrixXd::Zero(n, n);
  a.flat.assign(n, false);
  if (n == 0) return a;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(information);
  const Eigen::VectorXd& lambda = eigen.eigenvalues();  // ascending
  const double threshold =
      std::max(rule.min_curvature, rule.min_relative_curvature * lambda[n - 1]);
  for (int e = 0; e < n; ++e) {
    const Eigen::VectorXd direction = eigen.eigenvectors().col(e);
    if (lambda[e] > threshold) {
      a.covariance += direction * direction.transpose() / lambda[e];
      continue;
    }
    for (int j = 0; j < n; ++j) {
      if (std::abs(direction[j]) <= rule.involvement) continue;
      a.flat[j] = true;
      if (e == 0) a.flattest.push_back(j);
    }
  }
  return a;
}

}  // namespace proxima

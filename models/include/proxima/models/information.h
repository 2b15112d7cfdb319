#ifndef PROXIMA_MODELS_INFORMATION_H_
#define PROXIMA_MODELS_INFORMATION_H_

#include <vector>

#include <Eigen/Core>

namespace proxima {

/// When a direction of the information is flat: its curvature (eigenvalue)
/// is below min_curvature, or below min_relative_curvature times the
/// largest. The information is in units where a parameter's own scale is 1
/// (ln of a level, a relative change), so 1 / sqrt(curvature) is the
/// 1-sigma spread along the direction in those units.
struct FlatDirectionRule {
  double min_curvature = 0.0;
  double min_relative_curvature = 0.0;
  /// A parameter is in a direction where its component is beyond this.
  double involvement = 0.1;
};

/// What the information (the Fisher information, or the Hessian of a
/// negative log-likelihood at its minimum) says of its parameters: the one
/// identifiability verdict of the noise tuning and of the calibration.
struct InformationAnalysis {
  /// The inverse over the directions that are not flat (a pseudo-inverse:
  /// a flat direction adds nothing); the inverse when none is flat.
  Eigen::MatrixXd covariance;
  /// Per parameter: it is in a flat direction.
  std::vector<bool> flat;
  /// The parameters of the flattest direction when it is flat (which the
  /// data cannot separate), else empty.
  std::vector<int> flattest;
};

/// Eigen-decomposes the symmetric `information` and judges its directions
/// by `rule`.
InformationAnalysis AnalyseInformation(const Eigen::MatrixXd& information,
                                       const FlatDirectionRule& rule);

}  // namespace proxima

#endif  // PROXIMA_MODELS_INFORMATION_H_

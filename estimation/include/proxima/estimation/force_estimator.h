#ifndef PROXIMA_ESTIMATION_FORCE_ESTIMATOR_H_
#define PROXIMA_ESTIMATION_FORCE_ESTIMATOR_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/estimator_summary.h"
#include "proxima/models/translational_model.h"

namespace proxima {

/// Which estimator runs.
enum class EstimatorKind { kMhe, kEkf };

/// "mhe" or "ekf"; throws std::invalid_argument.
EstimatorKind ParseEstimatorKind(const std::string& name);
std::string EstimatorKindName(EstimatorKind kind);
std::vector<std::string> EstimatorKindNames();

/// The external-force estimators of the translational model behind one
/// interface, whatever their force model: what a controller or a log
/// pipeline holds when the estimator is chosen at run time. The summary's
/// state starts with [p, v, F] (indices state::kForce.. hold the force).
class ForceEstimator {
 public:
  /// y = [p (3), v (3), thrust, roll, pitch, yaw].
  using Measurement = Eigen::Matrix<double, 10, 1>;
  virtual ~ForceEstimator() = default;
  /// Adds a sample and returns the newest estimate.
  virtual EstimatorSummary Update(double time, const Measurement& y) = 0;
  /// Forgets everything; the next sample restarts the estimator.
  virtual void Reset() = 0;
};

/// The MHE or the EKF with the options' force model, for a vehicle of
/// `mass` [kg] and `linear_drag` [N s/m]. Throws std::invalid_argument for
/// options that do not fit that model.
std::unique_ptr<ForceEstimator> MakeForceEstimator(EstimatorKind kind,
                                                   const EstimatorOptions& options,
                                                   double mass, double linear_drag = 0.0);

/// Calls visit(model) with the model functor of the options' force model
/// (TranslationalModel, ForceRateModel or GaussMarkovForceModel), for code
/// templated on the model.
template <class Visitor>
decltype(auto) VisitForceModel(const EstimatorOptions& options, Visitor&& visit) {
  switch (options.force_model) {
    case ForceModel::kForceRate:
      return visit(ForceRateModel());
    case ForceModel::kGaussMarkov:
      return visit(GaussMarkovForceModel{options.force_time_constant});
    case ForceModel::kRandomWalk:
      break;
  }
  return visit(TranslationalModel());
}

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_FORCE_ESTIMATOR_H_

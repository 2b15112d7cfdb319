#ifndef PROXIMA_ESTIMATION_FORCE_ESTIMATOR_H_
#define PROXIMA_ESTIMATION_FORCE_ESTIMATOR_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/estimator_summary.h"
#include "proxima/models/accelerometer_model.h"
#include "proxima/models/translational_model.h"

namespace proxima {

/// Which estimator runs.
enum class EstimatorKind { kMhe, kEkf };

/// "mhe" or "ekf"; throws std::invalid_argument.
EstimatorKind ParseEstimatorKind(const std::string& name);
std::string EstimatorKindName(EstimatorKind kind);
std::vector<std::string> EstimatorKindNames();

/// What the vehicle measured at one time, for any force estimator. Position,
/// velocity and the specific force may each be absent (a multi-rate log's
/// sample); the inputs are always given (held or interpolated, as the
/// vehicle applied them). A thrust marked unreliable (a saturated throttle)
/// is not used: the estimator leaves it to the model, so it does not become
/// a force.
struct FlightSample {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world, z up [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< [m/s]
  /// Body specific force (forward-left-up, +g on z at rest) [m/s^2]; used
  /// by the accelerometer model only.
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();
  double thrust = 0.0;                                 ///< collective [N]
  Eigen::Vector3d attitude = Eigen::Vector3d::Zero();  ///< roll, pitch, yaw [rad]
  bool has_position = true;
  bool has_velocity = true;
  bool has_specific_force = false;
  bool thrust_reliable = true;
};

/// The measurement vector [outputs, inputs] and mask of a sample for an
/// estimator type (BasicMovingHorizonEstimator or BasicEkfObserver of a model).
template <class Estimator>
void ToEstimatorMeasurement(const FlightSample& sample, typename Estimator::Measurement* y,
                            typename Estimator::MeasurementMask* mask) {
  constexpr int no = Estimator::kNo;
  y->setZero();
  mask->setConstant(true);
  y->template segment<3>(state::kPosition) = sample.position;
  y->template segment<3>(state::kVelocity) = sample.velocity;
  mask->template segment<3>(state::kPosition).setConstant(sample.has_position);
  mask->template segment<3>(state::kVelocity).setConstant(sample.has_velocity);
  if constexpr (no == AccelerometerModel::kNumOutputs) {
    y->template segment<3>(AccelerometerModel::kSpecificForce) = sample.specific_force;
    mask->template segment<3>(AccelerometerModel::kSpecificForce)
        .setConstant(sample.has_specific_force);
  }
  (*y)[no + input::kThrust] = sample.thrust;
  (*mask)[no + input::kThrust] = sample.thrust_reliable;
  y->template segment<3>(no + input::kRoll) = sample.attitude;
}

/// The external-force estimators of the translational model behind one
/// interface, whatever their force model: what a controller or a log
/// pipeline holds when the estimator is chosen at run time. The summary's
/// state starts with [p, v, F] (indices state::kForce.. hold the force).
class ForceEstimator {
 public:
  /// y = [p (3), v (3), thrust, roll, pitch, yaw]: a full-rate sample.
  using Measurement = Eigen::Matrix<double, 10, 1>;
  virtual ~ForceEstimator() = default;
  /// Adds a sample and returns the newest estimate.
  virtual EstimatorSummary Update(double time, const FlightSample& sample) = 0;
  /// Adds a sample with every channel but the specific force.
  EstimatorSummary Update(double time, const Measurement& y);
  /// Forgets everything; the next sample restarts the estimator.
  virtual void Reset() = 0;
};

/// The MHE or the EKF with the options' force model, for a vehicle of
/// `mass` [kg] and rotor `drag` (in the model: the estimated force is the
/// rest). Throws std::invalid_argument for options that do not fit that
/// model or an invalid drag.
std::unique_ptr<ForceEstimator> MakeForceEstimator(EstimatorKind kind,
                                                   const EstimatorOptions& options, double mass,
                                                   const RotorDrag& drag = {});

/// Calls visit(model) with the model functor of the options' force model
/// (TranslationalModel, ForceRateModel, GaussMarkovForceModel, or
/// AccelerometerModel with the accelerometer), for code templated on the model.
template <class Visitor>
decltype(auto) VisitForceModel(const EstimatorOptions& options, Visitor&& visit) {
  if (options.model.accelerometer) return visit(AccelerometerModel());
  switch (options.model.force_model) {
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

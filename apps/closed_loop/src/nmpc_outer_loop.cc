#include "proxima/closed_loop/nmpc_outer_loop.h"

#include <chrono>

namespace proxima {
namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

NmpcOuterLoop::NmpcOuterLoop(const NmpcOptions& nmpc, const EstimatorOptions& estimator,
                             double mass, double linear_drag, ReferenceFunction reference,
                             bool use_force, double switch_time)
    : nmpc_(nmpc, mass, linear_drag),
      mhe_(MakeForceEstimator(EstimatorKind::kMhe, estimator, mass, linear_drag)),
      reference_(std::move(reference)),
      use_force_(use_force),
      switch_time_(switch_time),
      dt_(nmpc.dt) {}

void NmpcOuterLoop::PrepareFor(double time) {
  for (int k = 0; k <= nmpc_.horizon(); ++k) {
    const PositionReference r = reference_(time + k * dt_);
    NonlinearMpc::State x;
    x << r.position, r.velocity;
    nmpc_.SetReference(k, x, r.yaw);
  }
  nmpc_.SetForce(use_force_ && time >= switch_time_ ? force_ : Eigen::Vector3d::Zero());
  nmpc_.Preparation();
}

Eigen::Vector4d NmpcOuterLoop::Update(double time, const MotionCaptureSample& measurement,
                                      const PositionReference& /*reference*/, double dt) {
  NonlinearMpc::State x0;
  x0 << measurement.position, measurement.velocity;
  auto start = std::chrono::steady_clock::now();
  if (nmpc_times_.empty()) PrepareFor(time);  // the first tick: no earlier preparation
  const NmpcSummary control = nmpc_.Feedback(x0);
  double nmpc_time = Seconds(start);
  nmpc_failures_ += control.fallback_used;

  start = std::chrono::steady_clock::now();
  // As in a log: the commanded thrust, and the attitude as measured (the
  // attitude loop lags the NMPC's angle set-points).
  ForceEstimator::Measurement y;
  y << measurement.position, measurement.velocity, control.input[0], measurement.euler;
  const EstimatorSummary estimate = mhe_->Update(time, y);
  mhe_times_.push_back(Seconds(start));
  if (estimate.status == EstimatorStatus::kSolverFailure) {
    ++estimator_failures_;
  } else {
    force_ = estimate.state.segment<3>(state::kForce);
  }

  start = std::chrono::steady_clock::now();
  PrepareFor(time + dt);
  nmpc_times_.push_back(nmpc_time + Seconds(start));
  return control.input;
}

}  // namespace proxima

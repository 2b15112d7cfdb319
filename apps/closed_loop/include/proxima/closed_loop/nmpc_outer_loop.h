#ifndef PROXIMA_CLOSED_LOOP_NMPC_OUTER_LOOP_H_
#define PROXIMA_CLOSED_LOOP_NMPC_OUTER_LOOP_H_

#include <functional>
#include <memory>
#include <vector>

#include "proxima/closed_loop/outer_loop.h"
#include "proxima/control/nonlinear_mpc.h"
#include "proxima/estimation/force_estimator.h"

namespace proxima {

/// The NMPC as the first stage of the paper's controller, with its force
/// parameter from an NMHE that runs on the motion-capture stream and the
/// commanded inputs, as on the vehicle (the paper's Fig. 2).
///
/// Each tick runs the NMPC's feedback phase on the newest frame, feeds the
/// frame and the command just computed to the MHE, then prepares the next
/// step (shift, references, the newest force estimate, linearisation): a
/// real-time iteration whose force is one tick old. The force is used from
/// `switch_time` on (the paper's green region); before it, and for the
/// nominal NMPC, the force parameter is zero while the MHE still runs.
class NmpcOuterLoop : public OuterLoopController {
 public:
  using ReferenceFunction = std::function<PositionReference(double)>;

  /// use_force false gives the nominal NMPC. Throws std::invalid_argument
  /// for invalid options.
  NmpcOuterLoop(const NmpcOptions& nmpc, const EstimatorOptions& estimator,
                double mass, double linear_drag, ReferenceFunction reference,
                bool use_force, double switch_time);

  Eigen::Vector4d Update(double time, const MotionCaptureSample& measurement,
                         const PositionReference& reference, double dt) override;

  std::optional<Eigen::Vector3d> ForceEstimate() const override { return force_; }
  /// Wall times of each tick's NMPC (feedback + preparation) and MHE [s].
  const std::vector<double>& nmpc_times() const { return nmpc_times_; }
  const std::vector<double>& mhe_times() const { return mhe_times_; }
  int nmpc_failures() const { return nmpc_failures_; }
  int estimator_failures() const { return estimator_failures_; }

 private:
  void PrepareFor(double time);

  NonlinearMpc nmpc_;
  std::unique_ptr<ForceEstimator> mhe_;  // the MHE with the options' force model
  ReferenceFunction reference_;
  bool use_force_;
  double switch_time_;
  double dt_;
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
  std::vector<double> nmpc_times_, mhe_times_;
  int nmpc_failures_ = 0;
  int estimator_failures_ = 0;
};

}  // namespace proxima

#endif  // PROXIMA_CLOSED_LOOP_NMPC_OUTER_LOOP_H_

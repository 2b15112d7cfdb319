#ifndef PROXIMA_CONTROL_NMPC_OUTER_LOOP_H_
#define PROXIMA_CONTROL_NMPC_OUTER_LOOP_H_

#include "proxima/control/nonlinear_mpc.h"
#include "proxima/control/outer_loop.h"

namespace proxima {

/// The NMPC as the first stage of the paper's controller (its Fig. 2), one
/// real-time iteration per tick: Feedback runs the feedback phase on the
/// newest frame; Prepare shifts, sets the references over the horizon and
/// the force parameter, and linearises for the next tick, so the force the
/// NMPC uses is the estimate made from the previous frame and command. The
/// force is used from `force_from` on (the paper's green region); before
/// it, without an estimate, and for the nominal NMPC (use_force false) the
/// force parameter is zero.
class NmpcOuterLoop : public OuterLoopController {
 public:
  /// Throws std::invalid_argument for invalid options. With a ceiling the
  /// NMPC predicts its pull (NonlinearMpc::SetCeiling) and the force it is
  /// prepared with is the rest.
  NmpcOuterLoop(const NmpcOptions& options, double mass, const RotorDrag& drag, bool use_force,
                double force_from, const std::optional<CeilingKnowledge>& ceiling = std::nullopt);

  Eigen::Vector4d Feedback(double time, const MotionCaptureSample& frame,
                           const ReferenceTrajectory& reference, double dt) override;
  void Prepare(double next_time, const std::optional<Eigen::Vector3d>& force,
               const ReferenceTrajectory& reference) override;
  const OuterLoopStatistics& statistics() const override { return statistics_; }

 private:
  NonlinearMpc nmpc_;
  double dt_;  // of the horizon's intervals [s]
  bool use_force_;
  double force_from_;
  bool prepared_ = false;
  double feedback_time_ = 0.0;  // of the current tick [s]
  OuterLoopStatistics statistics_;
};

}  // namespace proxima

#endif  // PROXIMA_CONTROL_NMPC_OUTER_LOOP_H_

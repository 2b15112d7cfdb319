#ifndef PROXIMA_CONTROL_OUTER_LOOP_H_
#define PROXIMA_CONTROL_OUTER_LOOP_H_

#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "proxima/control/position_pid.h"
#include "proxima/models/motion_capture.h"

namespace proxima {

/// The reference at any time: an outer loop reads it at its tick, an NMPC
/// over its whole horizon.
using ReferenceTrajectory = std::function<PositionReference(double time)>;

/// What an outer loop did over a flight.
struct OuterLoopStatistics {
  std::vector<double> solve_times;  ///< per tick, feedback and preparation [s]
  int fallbacks = 0;                ///< ticks that applied a fallback input
};

/// The first stage of the paper's controller: from a motion-capture frame
/// and the reference to u = [thrust N, roll, pitch, yaw rad] for the
/// attitude loop. A tick is split as a real-time iteration is: Feedback on
/// the newest frame, then (after the force estimator has seen the frame and
/// the command) Prepare for the next tick with the newest force estimate.
class OuterLoopController {
 public:
  virtual ~OuterLoopController() = default;
  /// The command for the frame; dt [s] is the control period.
  virtual Eigen::Vector4d Feedback(double time, const MotionCaptureSample& frame,
                                   const ReferenceTrajectory& reference, double dt) = 0;
  /// Readies the next tick at `next_time` with the external-force estimate
  /// (none without an estimator) [N].
  virtual void Prepare(double next_time, const std::optional<Eigen::Vector3d>& force,
                       const ReferenceTrajectory& reference) = 0;
  virtual const OuterLoopStatistics& statistics() const = 0;
};

/// The PID position controller behind the OuterLoopController interface.
/// With a force estimate, from `force_from` on, it cancels the force by
/// feeding -F / m forward as acceleration (the PID + MHE flight).
class PidOuterLoop : public OuterLoopController {
 public:
  PidOuterLoop(const PositionPidOptions& options, double mass, double force_from = 0.0)
      : pid_(options, mass), mass_(mass), force_from_(force_from) {}

  Eigen::Vector4d Feedback(double time, const MotionCaptureSample& frame,
                           const ReferenceTrajectory& reference, double dt) override {
    PositionReference r = reference(time);
    if (force_ && time >= force_from_) r.acceleration -= *force_ / mass_;
    return pid_.Update(frame.position, frame.velocity, r, dt);
  }
  void Prepare(double /*next_time*/, const std::optional<Eigen::Vector3d>& force,
               const ReferenceTrajectory& /*reference*/) override {
    force_ = force;
  }
  const OuterLoopStatistics& statistics() const override { return statistics_; }

 private:
  PositionPid pid_;
  double mass_, force_from_;
  std::optional<Eigen::Vector3d> force_;
  OuterLoopStatistics statistics_;  // nothing to time: a PID step is free
};

}  // namespace proxima

#endif  // PROXIMA_CONTROL_OUTER_LOOP_H_

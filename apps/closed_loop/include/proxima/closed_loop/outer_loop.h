#ifndef PROXIMA_CLOSED_LOOP_OUTER_LOOP_H_
#define PROXIMA_CLOSED_LOOP_OUTER_LOOP_H_

#include <optional>

#include <Eigen/Core>

#include "proxima/control/position_pid.h"
#include "proxima/models/motion_capture.h"

namespace proxima {

/// The first stage of the paper's controller: from a motion-capture frame
/// and a reference to u = [thrust N, roll, pitch, yaw rad] for the attitude
/// loop. Implemented by the PID baseline (and the NMPCs).
class OuterLoopController {
 public:
  virtual ~OuterLoopController() = default;
  /// Called at the controller rate; dt [s] since the previous call.
  virtual Eigen::Vector4d Update(double time,
                                 const MotionCaptureSample& measurement,
                                 const PositionReference& reference,
                                 double dt) = 0;
  /// The controller's external-force estimate, if it has one [N].
  virtual std::optional<Eigen::Vector3d> ForceEstimate() const { return std::nullopt; }
};

/// The PID position controller behind the OuterLoopController interface.
class PidOuterLoop : public OuterLoopController {
 public:
  PidOuterLoop(const PositionPidOptions& options, double mass)
      : pid_(options, mass) {}
  Eigen::Vector4d Update(double /*time*/,
                         const MotionCaptureSample& measurement,
                         const PositionReference& reference,
                         double dt) override {
    return pid_.Update(measurement.position, measurement.velocity, reference,
                       dt);
  }

 private:
  PositionPid pid_;
};

}  // namespace proxima

#endif  // PROXIMA_CLOSED_LOOP_OUTER_LOOP_H_

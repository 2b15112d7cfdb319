#ifndef PROXIMA_CONTROL_DELAY_COMPENSATION_H_
#define PROXIMA_CONTROL_DELAY_COMPENSATION_H_

#include <deque>
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "proxima/control/outer_loop.h"
#include "proxima/models/ceiling_thrust_gain.h"
#include "proxima/models/rotor_drag.h"

namespace proxima {

/// The commands an outer loop sent, each applied from its time until the
/// next: what drove the vehicle at any recent time.
class CommandHistory {
 public:
  /// Records `u` applied from `time` on; times must not go back (an
  /// earlier time clears the history: a restart).
  void Add(double time, const Eigen::Vector4d& u);
  /// The command applied at `time`: none before the first.
  std::optional<Eigen::Vector4d> At(double time) const;
  /// Forgets the commands that ended before `time`.
  void DropBefore(double time);

  struct Entry {
    double time;
    Eigen::Vector4d u;
  };
  const std::deque<Entry>& entries() const { return entries_; }

 private:
  std::deque<Entry> entries_;
};

/// Predicts the state of `frame` (captured at frame.capture_time) forward
/// to `time` under the commands of `history` with the NMPC's prediction
/// model (thrust along body z at the commanded attitude, the external force
/// `force` [N], the rotor drag, and under a known ceiling its pull:
/// ProximityAwareModel, where `force` is the rest), RK4 in steps of at most
/// 1 ms. Returns the frame as it is when no command covers its capture
/// time (the first ticks) or it is not older than `time`; the
/// prediction's capture_time is `time`.
MotionCaptureSample PredictFrame(const MotionCaptureSample& frame, double time,
                                 const CommandHistory& history, const Eigen::Vector3d& force,
                                 double mass, const RotorDrag& drag,
                                 const std::optional<CeilingKnowledge>& ceiling = std::nullopt);

/// An outer loop that sees each motion-capture frame as predicted from its
/// capture to the tick (PredictFrame, with the newest force estimate the
/// loop was prepared with): the latency of the motion capture, known from
/// its time stamps, no longer delays the feedback. Everything else is the
/// wrapped loop's.
class DelayCompensatedOuterLoop : public OuterLoopController {
 public:
  /// Throws std::invalid_argument without a loop or with a mass <= 0. With
  /// a ceiling, the prediction has its pull (as the loop's NMPC does).
  DelayCompensatedOuterLoop(std::unique_ptr<OuterLoopController> loop, double mass,
                            const RotorDrag& drag,
                            const std::optional<CeilingKnowledge>& ceiling = std::nullopt);

  Eigen::Vector4d Feedback(double time, const MotionCaptureSample& frame,
                           const ReferenceTrajectory& reference, double dt) override;
  void Prepare(double next_time, const std::optional<Eigen::Vector3d>& force,
               const ReferenceTrajectory& reference) override;
  const OuterLoopStatistics& statistics() const override { return loop_->statistics(); }

 private:
  std::unique_ptr<OuterLoopController> loop_;
  double mass_;
  RotorDrag drag_;
  std::optional<CeilingKnowledge> ceiling_;
  CommandHistory history_;
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
};

}  // namespace proxima

#endif  // PROXIMA_CONTROL_DELAY_COMPENSATION_H_

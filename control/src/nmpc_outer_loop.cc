#include "proxima/control/nmpc_outer_loop.h"

#include <chrono>

namespace proxima {
namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

NmpcOuterLoop::NmpcOuterLoop(const NmpcOptions& options, double mass, const RotorDrag& drag,
                             bool use_force, double force_from,
                             const std::optional<CeilingKnowledge>& ceiling)
    : nmpc_(options, mass, drag), dt_(options.dt), use_force_(use_force), force_from_(force_from) {
  nmpc_.SetCeiling(ceiling);
}

Eigen::Vector4d NmpcOuterLoop::Feedback(double time, const MotionCaptureSample& frame,
                                        const ReferenceTrajectory& reference, double /*dt*/) {
  const auto start = std::chrono::steady_clock::now();
  if (!prepared_) Prepare(time, std::nullopt, reference);  // the first tick
  NonlinearMpc::State x0;
  x0 << frame.position, frame.velocity;
  const NmpcSummary control = nmpc_.Feedback(x0);
  statistics_.fallbacks += control.fallback_used;
  feedback_time_ = Seconds(start);
  return control.input;
}

void NmpcOuterLoop::Prepare(double next_time, const std::optional<Eigen::Vector3d>& force,
                            const ReferenceTrajectory& reference) {
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k <= nmpc_.horizon(); ++k) {
    const PositionReference r = reference(next_time + k * dt_);
    NonlinearMpc::State x;
    x << r.position, r.velocity;
    nmpc_.SetReference(k, x, r.yaw);
  }
  const bool use = use_force_ && force && next_time >= force_from_;
  nmpc_.SetForce(use ? *force : Eigen::Vector3d::Zero());
  nmpc_.Preparation();
  if (prepared_) statistics_.solve_times.push_back(feedback_time_ + Seconds(start));
  prepared_ = true;
}

}  // namespace proxima

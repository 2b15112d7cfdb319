#include "proxima/control/delay_compensation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "proxima/models/integrators.h"
#include "proxima/models/state_layout.h"
#include "proxima/models/translational_model.h"

namespace proxima {
namespace {

// The prediction's RK4 step: the attitude loop and the motors act in
// milliseconds, so finer steps model nothing that the commands hold.
constexpr double kMaxPredictionStep = 1e-3;

}  // namespace

void CommandHistory::Add(double time, const Eigen::Vector4d& u) {
  if (!entries_.empty() && time < entries_.back().time) entries_.clear();
  entries_.push_back({time, u});
}

std::optional<Eigen::Vector4d> CommandHistory::At(double time) const {
  // The last entry at or before `time`.
  auto after = std::upper_bound(entries_.begin(), entries_.end(), time,
                                [](double t, const Entry& e) { return t < e.time; });
  if (after == entries_.begin()) return std::nullopt;
  return std::prev(after)->u;
}

void CommandHistory::DropBefore(double time) {
  // Keep the entry in force at `time`.
  while (entries_.size() > 1 && entries_[1].time <= time) entries_.pop_front();
}

MotionCaptureSample PredictFrame(const MotionCaptureSample& frame, double time,
                                 const CommandHistory& history, const Eigen::Vector3d& force,
                                 double mass, const RotorDrag& drag) {
  const double start = frame.capture_time;
  if (!(time > start) || !history.At(start)) return frame;
  const ExplicitRk4<TranslationalModel> rk4;
  const std::array<double, parameter::kSize> p = MakeModelParameters(mass, drag);
  Eigen::Matrix<double, state::kSize, 1> x;
  x << frame.position, frame.velocity, force;
  const auto& entries = history.entries();
  double t = start;
  while (t < time) {
    // The command in force at t and when the next one takes over.
    auto next =
        std::upper_bound(entries.begin(), entries.end(), t,
                         [](double s, const CommandHistory::Entry& e) { return s < e.time; });
    const Eigen::Vector4d u = std::prev(next)->u;
    const double piece_end = next == entries.end() ? time : std::min(time, next->time);
    const int steps =
        std::max(1, static_cast<int>(std::ceil((piece_end - t) / kMaxPredictionStep)));
    const double h = (piece_end - t) / steps;
    for (int s = 0; s < steps; ++s) {
      Eigen::Matrix<double, state::kSize, 1> x_next;
      if (!rk4.Step(x.data(), u.data(), p.data(), h, x_next.data())) return frame;
      x = x_next;
    }
    t = piece_end;
  }
  MotionCaptureSample predicted = frame;
  predicted.capture_time = time;
  predicted.position = x.segment<3>(state::kPosition);
  predicted.velocity = x.segment<3>(state::kVelocity);
  return predicted;
}

DelayCompensatedOuterLoop::DelayCompensatedOuterLoop(std::unique_ptr<OuterLoopController> loop,
                                                     double mass, const RotorDrag& drag)
    : loop_(std::move(loop)), mass_(mass), drag_(drag) {
  if (!loop_) throw std::invalid_argument("delay compensation needs an outer loop to feed");
  if (!(mass > 0.0) || !std::isfinite(mass)) {
    throw std::invalid_argument("delay compensation needs a mass > 0 kg");
  }
}

Eigen::Vector4d DelayCompensatedOuterLoop::Feedback(double time, const MotionCaptureSample& frame,
                                                    const ReferenceTrajectory& reference,
                                                    double dt) {
  history_.DropBefore(frame.capture_time);
  const MotionCaptureSample predicted = PredictFrame(frame, time, history_, force_, mass_, drag_);
  const Eigen::Vector4d u = loop_->Feedback(time, predicted, reference, dt);
  history_.Add(time, u);
  return u;
}

void DelayCompensatedOuterLoop::Prepare(double next_time,
                                        const std::optional<Eigen::Vector3d>& force,
                                        const ReferenceTrajectory& reference) {
  if (force) force_ = *force;
  loop_->Prepare(next_time, force, reference);
}

}  // namespace proxima

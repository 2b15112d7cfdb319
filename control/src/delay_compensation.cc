#include "proxima/control/delay_compensation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "proxima/control/force_parameterized_model.h"
#include "proxima/models/integrators.h"
#include "proxima/models/state_layout.h"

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

namespace {

// PredictFrame with the NMPC's prediction model `Model` (x = [p, v]; its
// parameters the model's and the force).
template <class Model>
MotionCaptureSample Predict(const Model& model, const MotionCaptureSample& frame, double time,
                            const CommandHistory& history, const Eigen::Vector3d& force,
                            double mass, const RotorDrag& drag) {
  const ExplicitRk4<Model> rk4(model);
  std::array<double, Model::kNumParameters> p{};
  const std::array<double, parameter::kSize> vehicle = MakeModelParameters(mass, drag);
  std::copy(vehicle.begin(), vehicle.end(), p.begin());
  for (int i = 0; i < 3; ++i) p[ForceParameterizedModel::kForceParameter + i] = force[i];
  Eigen::Matrix<double, 6, 1> x;
  x << frame.position, frame.velocity;
  const auto& entries = history.entries();
  double t = frame.capture_time;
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
      Eigen::Matrix<double, 6, 1> x_next;
      if (!rk4.Step(x.data(), u.data(), p.data(), h, x_next.data())) return frame;
      x = x_next;
    }
    t = piece_end;
  }
  MotionCaptureSample predicted = frame;
  predicted.capture_time = time;
  predicted.position = x.head<3>();
  predicted.velocity = x.tail<3>();
  return predicted;
}

}  // namespace

MotionCaptureSample PredictFrame(const MotionCaptureSample& frame, double time,
                                 const CommandHistory& history, const Eigen::Vector3d& force,
                                 double mass, const RotorDrag& drag,
                                 const std::optional<CeilingKnowledge>& ceiling) {
  if (!(time > frame.capture_time) || !history.At(frame.capture_time)) return frame;
  if (ceiling) {
    return Predict(ProximityAwareModel{*ceiling}, frame, time, history, force, mass, drag);
  }
  return Predict(ForceParameterizedModel(), frame, time, history, force, mass, drag);
}

DelayCompensatedOuterLoop::DelayCompensatedOuterLoop(std::unique_ptr<OuterLoopController> loop,
                                                     double mass, const RotorDrag& drag,
                                                     const std::optional<CeilingKnowledge>& ceiling)
    : loop_(std::move(loop)), mass_(mass), drag_(drag), ceiling_(ceiling) {
  if (!loop_) throw std::invalid_argument("delay compensation needs an outer loop to feed");
  if (!(mass > 0.0) || !std::isfinite(mass)) {
    throw std::invalid_argument("delay compensation needs a mass > 0 kg");
  }
}

Eigen::Vector4d DelayCompensatedOuterLoop::Feedback(double time, const MotionCaptureSample& frame,
                                                    const ReferenceTrajectory& reference,
                                                    double dt) {
  history_.DropBefore(frame.capture_time);
  const MotionCaptureSample predicted =
      PredictFrame(frame, time, history_, force_, mass_, drag_, ceiling_);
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

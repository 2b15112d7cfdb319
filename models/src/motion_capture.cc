#include "proxima/models/motion_capture.h"

#include <stdexcept>

#include "proxima/models/rotation.h"

namespace proxima {

bool MotionCaptureOptions::IsValid(std::string* error) const {
  if (!(rate > 0.0)) {
    *error = "motion capture rate must be > 0 Hz, got " + std::to_string(rate);
    return false;
  }
  if (!(position_noise >= 0.0) || !(attitude_noise >= 0.0) || !(velocity_noise >= 0.0) ||
      !(latency >= 0.0)) {
    *error = "motion capture noise levels and latency must be >= 0";
    return false;
  }
  if (!(outlier_probability >= 0.0 && outlier_probability < 1.0) || !(outlier_size >= 0.0)) {
    *error =
        "motion capture outlier_probability must be in [0, 1) and "
        "outlier_size >= 0";
    return false;
  }
  if (!(drop_probability >= 0.0 && drop_probability < 1.0)) {
    *error = "motion capture drop_probability must be in [0, 1), got " +
             std::to_string(drop_probability);
    return false;
  }
  return true;
}

MotionCaptureSensor::MotionCaptureSensor(MotionCaptureOptions options)
    : options_(options), rng_(options.seed) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument(error);
}

void MotionCaptureSensor::Observe(double time, const PlantState& truth) {
  const double period = 1.0 / options_.rate;
  // A nanosecond of slack keeps frames on the grid despite rounding.
  while (next_frame_ * period <= time + 1e-9) {
    const double capture_time = next_frame_ * period;
    ++next_frame_;
    ++frames_captured_;
    // Draw the noise even for dropped frames: a seed gives the same noise
    // sequence whatever the drop probability.
    MotionCaptureSample sample;
    sample.capture_time = capture_time;
    const Eigen::Vector3d euler = EulerZyxFromQuaternion(truth.attitude);
    for (int i = 0; i < 3; ++i) {
      sample.position[i] = truth.position[i] + options_.position_noise * normal_(rng_);
      sample.velocity[i] = truth.velocity[i] + options_.velocity_noise * normal_(rng_);
      sample.euler[i] = euler[i] + options_.attitude_noise * normal_(rng_);
    }
    sample.euler[2] = WrapAngle(sample.euler[2]);
    if (options_.outlier_probability > 0.0 && uniform_(rng_) < options_.outlier_probability) {
      const Eigen::Vector3d direction(normal_(rng_), normal_(rng_), normal_(rng_));
      sample.position += options_.outlier_size * direction.normalized();
    }
    if (uniform_(rng_) < options_.drop_probability) {
      ++frames_dropped_;
      continue;
    }
    in_flight_.push_back(sample);
  }
}

std::optional<MotionCaptureSample> MotionCaptureSensor::Latest(double time) {
  while (!in_flight_.empty() && in_flight_.front().capture_time + options_.latency <= time + 1e-9) {
    latest_ = in_flight_.front();
    in_flight_.pop_front();
  }
  return latest_;
}

}  // namespace proxima

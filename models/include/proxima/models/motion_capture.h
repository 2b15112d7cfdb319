#ifndef PROXIMA_MODELS_MOTION_CAPTURE_H_
#define PROXIMA_MODELS_MOTION_CAPTURE_H_

#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>

#include <Eigen/Core>

#include "proxima/models/multirotor_plant.h"

namespace proxima {

/// A motion-capture system (defaults: OptiTrack-like, docs/design.md).
struct MotionCaptureOptions {
  double rate = 240.0;             ///< frames per second [Hz]
  double position_noise = 0.0002;  ///< white noise std per axis [m]
  double attitude_noise = 0.0012;  ///< white noise std per angle [rad] (~0.07 deg)
  /// White noise std of the velocity the system's own filter reports [m/s].
  double velocity_noise = 0.005;
  double latency = 0.007;          ///< capture to delivery [s]
  double drop_probability = 0.01;  ///< chance a frame is lost [0, 1)
  /// Chance that a frame is a glitch: its position jumps by outlier_size in
  /// a random direction (a marker swap or reflection) [0, 1).
  double outlier_probability = 0.0;
  double outlier_size = 0.05;  ///< [m]
  std::uint64_t seed = 1;

  bool IsValid(std::string* error) const;
};

/// One delivered frame.
struct MotionCaptureSample {
  double capture_time = 0.0;                           ///< when the frame was taken [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< world [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< world [m/s]
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();     ///< roll, pitch, yaw [rad]
};

/// Samples a plant state at a fixed frame rate, adds noise, drops frames and
/// delivers each frame `latency` seconds after its capture. Seeded.
class MotionCaptureSensor {
 public:
  /// Throws std::invalid_argument if the options are invalid.
  explicit MotionCaptureSensor(MotionCaptureOptions options);

  /// Called as simulated time advances: captures every frame due by `time`.
  void Observe(double time, const PlantState& truth);

  /// The newest frame delivered by `time`, if any.
  std::optional<MotionCaptureSample> Latest(double time);

  /// Frames captured and frames dropped so far.
  int frames_captured() const { return frames_captured_; }
  int frames_dropped() const { return frames_dropped_; }

 private:
  MotionCaptureOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::deque<MotionCaptureSample> in_flight_;
  std::optional<MotionCaptureSample> latest_;
  long next_frame_ = 0;
  int frames_captured_ = 0;
  int frames_dropped_ = 0;
};

}  // namespace proxima

#endif  // PROXIMA_MODELS_MOTION_CAPTURE_H_

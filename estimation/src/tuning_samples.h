#ifndef PROXIMA_ESTIMATION_SRC_TUNING_SAMPLES_H_
#define PROXIMA_ESTIMATION_SRC_TUNING_SAMPLES_H_

#include <array>
#include <vector>

#include "proxima/estimation/noise_tuning.h"

namespace proxima::internal {

/// What the tuner's likelihood needs of a log, computed once: per sample the
/// measured position and velocity, the known acceleration of the measured
/// thrust and attitude, the body axis the rotor drag depends on, and how
/// the thrust and attitude noise reach each
/// axis's acceleration (the EKF's G Sigma_u G^T per axis, the cross-axis
/// terms dropped); the gap-free segments and the runs the likelihood uses.
class TuningSamples {
 public:
  struct Sample {
    double time;
    // Measured where has_*: a multi-rate log's rows between fixes carry
    // the inputs only.
    bool has_position, has_velocity;
    std::array<double, 3> position, velocity;
    std::array<double, 3> acceleration;  // thrust and gravity [m/s^2]
    // Variance of the acceleration per unit thrust and attitude variance.
    std::array<double, 3> thrust_gain, attitude_gain;
    // The body z axis, along which the rotor drag differs (RotorDragForce).
    std::array<double, 3> body_z;
    // With the accelerometer: the world-frame specific force less the
    // thrust's, R a - thrust R e3 / m = (F + drag) / m + R b [m/s^2].
    bool has_specific_force;
    std::array<double, 3> specific_force;
  };
  /// A run the filter goes through from a diffuse start; its innovations
  /// count from `first_counted` on.
  struct Run {
    int begin = 0, end = 0, first_counted = 0;
  };

  TuningSamples(const std::vector<double>& times,
                const std::vector<TuningMeasurement>& measurements,
                const NoiseTuningOptions& options);

  const std::vector<Sample>& samples() const { return samples_; }
  /// Gap-free segments (for the innovation check, every sample).
  const std::vector<Run>& segments() const { return segments_; }
  /// The segments cut to chunks spread over the log when it has more than
  /// max_samples samples.
  const std::vector<Run>& likelihood_runs() const { return likelihood_runs_; }
  /// The samples of `runs` whose innovations count (measured, past the
  /// burn-in).
  int CountedSamples(const std::vector<Run>& runs) const;

 private:
  void SetFirstCounted(Run* run) const;

  NoiseTuningOptions options_;
  std::vector<Sample> samples_;
  std::vector<Run> segments_;
  std::vector<Run> likelihood_runs_;
};

}  // namespace proxima::internal

#endif  // PROXIMA_ESTIMATION_SRC_TUNING_SAMPLES_H_

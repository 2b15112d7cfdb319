#ifndef PROXIMA_ESTIMATION_SRC_AXIS_KALMAN_LIKELIHOOD_H_
#define PROXIMA_ESTIMATION_SRC_AXIS_KALMAN_LIKELIHOOD_H_

#include <array>
#include <vector>

#include <Eigen/Core>

#include "proxima/estimation/noise_levels.h"
#include "proxima/estimation/noise_tuning.h"

namespace proxima::internal {

/// A log prepared for the tuner's likelihood: what does not depend on the
/// noise levels is computed once. The translational model splits into three
/// axes [p_i, v_i, F_i] driven by the known acceleration a_i of the measured
/// thrust and attitude; the thrust and attitude noise enter each axis's
/// velocity through the input Jacobian (the EKF's G Sigma_u G^T, cross-axis
/// terms dropped).
class AxisKalmanLikelihood {
 public:
  /// One contiguous run of samples the filter goes through from a diffuse
  /// start; innovations count from `first_counted` on.
  struct Run {
    int begin = 0, end = 0, first_counted = 0;
  };

  AxisKalmanLikelihood(const std::vector<double>& times,
                       const std::vector<TuningMeasurement>& measurements,
                       const NoiseTuningOptions& options);

  /// Gap-free segments, and the runs the likelihood uses: the segments cut
  /// to chunks spread over the log when it has more than max_samples.
  const std::vector<Run>& segments() const { return segments_; }
  const std::vector<Run>& likelihood_runs() const { return likelihood_runs_; }
  int CountedSamples(const std::vector<Run>& runs) const;

  /// Log-likelihood of the innovations of `runs` under the levels. With
  /// `check`, also fills the innovation statistics of those runs.
  double LogLikelihood(const NoiseLevels& levels, const std::vector<Run>& runs,
                       NoiseTuningResult* check = nullptr) const;

 private:
  struct Sample {
    double time;
    std::array<double, 3> position, velocity;
    std::array<double, 3> acceleration;  // known part: thrust, gravity [m/s^2]
    // Variance of a_i per unit thrust and attitude variance.
    std::array<double, 3> thrust_gain, attitude_gain;
  };
  std::vector<Run> Runs(const std::vector<Run>& segments, int max_samples) const;

  NoiseTuningOptions options_;
  std::vector<Sample> samples_;
  std::vector<Run> segments_;
  std::vector<Run> likelihood_runs_;
};

}  // namespace proxima::internal

#endif  // PROXIMA_ESTIMATION_SRC_AXIS_KALMAN_LIKELIHOOD_H_

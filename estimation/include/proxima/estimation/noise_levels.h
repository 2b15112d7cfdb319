#ifndef PROXIMA_ESTIMATION_NOISE_LEVELS_H_
#define PROXIMA_ESTIMATION_NOISE_LEVELS_H_

#include <array>
#include <string>

#include "proxima/estimation/estimator_options.h"

namespace proxima {

/// The noise model of the translational estimators as standard deviations,
/// horizontal (x, y) and vertical (z) apart where sensors and disturbances
/// usually differ. Measurement levels are per sample; process levels per
/// nominal interval EstimatorOptions::dt (a random walk: on an interval of
/// length h the variance is scaled by h / dt).
struct NoiseLevels {
  enum Level {
    kPositionXy,          ///< position measurement, x and y [m]
    kPositionZ,           ///< position measurement, z [m]
    kVelocityXy,          ///< velocity measurement, x and y [m/s]
    kVelocityZ,           ///< velocity measurement, z [m/s]
    kThrust,              ///< thrust measurement [N]
    kAttitude,            ///< roll, pitch and yaw measurement [rad]
    kPositionProcess,     ///< position process noise, every axis [m]
    kVelocityProcessXy,   ///< velocity process noise, x and y [m/s]
    kVelocityProcessZ,    ///< velocity process noise, z [m/s]
    kForceProcessXy,      ///< force random walk, x and y [N]
    kForceProcessZ,       ///< force random walk, z [N]
    kForceRateProcessXy,  ///< force-rate random walk (ForceRateModel), x and y [N/s]
    kForceRateProcessZ,   ///< force-rate random walk, z [N/s]
    kCount,
  };
  std::array<double, kCount> sigma{};

  double& operator[](int level) { return sigma[level]; }
  double operator[](int level) const { return sigma[level]; }

  /// "position_xy", ..., "force_rate_process_z".
  static const char* Name(int level);
  /// "m", "m/s", "N", "N/s" or "rad".
  static const char* Unit(int level);
};

/// The levels that the options' measurement and process weights encode
/// (horizontal levels from the x entries; the force-rate levels 0 unless
/// the model has them; the accelerometer's are AccelerometerNoiseOf's).
/// Throws std::invalid_argument for weights that do not fit the options' model.
NoiseLevels NoiseLevelsOf(const EstimatorOptions& options);

/// The options with their measurement and process weights set from the
/// levels (weight = 1 / sigma^2; the force-rate levels where the model has
/// a force rate); everything else, the accelerometer's weights too, is kept.
EstimatorOptions WithNoiseLevels(const EstimatorOptions& options, const NoiseLevels& levels);

}  // namespace proxima

#endif  // PROXIMA_ESTIMATION_NOISE_LEVELS_H_

#include "proxima/estimation/noise_levels.h"

#include <cmath>
#include <stdexcept>

#include "proxima/models/state_layout.h"

namespace proxima {
namespace {

using L = NoiseLevels;

// Measurement vector y = [p, v, thrust, roll, pitch, yaw] and process
// vector [p, v, F]: which level each entry takes.
constexpr int kMeasurementLevel[10] = {
    L::kPositionXy, L::kPositionXy, L::kPositionZ, L::kVelocityXy, L::kVelocityXy,
    L::kVelocityZ,  L::kThrust,     L::kAttitude,  L::kAttitude,   L::kAttitude};
constexpr int kProcessLevel[state::kSize + 3] = {
    L::kPositionProcess,   L::kPositionProcess,    L::kPositionProcess,    L::kVelocityProcessXy,
    L::kVelocityProcessXy, L::kVelocityProcessZ,   L::kForceProcessXy,     L::kForceProcessXy,
    L::kForceProcessZ,     L::kForceRateProcessXy, L::kForceRateProcessXy, L::kForceRateProcessZ};

}  // namespace

const char* NoiseLevels::Name(int level) {
  // A table, several names a line.
  // clang-format off
  static const char* const kNames[kCount] = {
      "position_xy",         "position_z",         "velocity_xy",     "velocity_z",
      "thrust",              "attitude",           "position_process", "velocity_process_xy",
      "velocity_process_z",  "force_process_xy",   "force_process_z",
      "force_rate_process_xy", "force_rate_process_z"};
  // clang-format on
  return kNames[level];
}

const char* NoiseLevels::Unit(int level) {
  switch (level) {
    case kPositionXy:
    case kPositionZ:
    case kPositionProcess:
      return "m";
    case kVelocityXy:
    case kVelocityZ:
    case kVelocityProcessXy:
    case kVelocityProcessZ:
      return "m/s";
    case kAttitude:
      return "rad";
    case kForceRateProcessXy:
    case kForceRateProcessZ:
      return "N/s";
    default:
      return "N";
  }
}

NoiseLevels NoiseLevelsOf(const EstimatorOptions& options) {
  const int nx = EstimatorStateCount(options);
  if (options.measurement_weight.size() != 10 || options.process_weight.size() != nx) {
    throw std::invalid_argument(
        "noise levels need the translational model's weights (10 "
        "measurement, " +
        std::to_string(nx) + " process)");
  }
  NoiseLevels levels;
  // The first entry of each level sets it (x for the horizontal ones).
  for (int i = 9; i >= 0; --i) {
    levels[kMeasurementLevel[i]] = 1.0 / std::sqrt(options.measurement_weight[i]);
  }
  for (int i = nx - 1; i >= 0; --i) {
    levels[kProcessLevel[i]] = 1.0 / std::sqrt(options.process_weight[i]);
  }
  return levels;
}

EstimatorOptions WithNoiseLevels(const EstimatorOptions& options, const NoiseLevels& levels) {
  EstimatorOptions tuned = options;
  tuned.measurement_weight.resize(10);
  for (int i = 0; i < 10; ++i) {
    tuned.measurement_weight[i] =
        1.0 / (levels[kMeasurementLevel[i]] * levels[kMeasurementLevel[i]]);
  }
  const int nx = EstimatorStateCount(options);
  tuned.process_weight.resize(nx);
  for (int i = 0; i < nx; ++i) {
    tuned.process_weight[i] = 1.0 / (levels[kProcessLevel[i]] * levels[kProcessLevel[i]]);
  }
  return tuned;
}

}  // namespace proxima

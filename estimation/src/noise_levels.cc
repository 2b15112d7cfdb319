#include "proxima/estimation/noise_levels.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace proxima {
namespace {

using L = NoiseLevels;
using Block = EstimatorModel::Block;
constexpr int kNone = -1;

// The level of each entry of a block (x, y, z; thrust, roll, pitch, yaw),
// kNone where NoiseLevels has none (the accelerometer's, AccelerometerNoise).
std::array<int, 4> MeasurementLevels(Block b) {
  switch (b) {
    case Block::kPosition:
      return {L::kPositionXy, L::kPositionXy, L::kPositionZ, kNone};
    case Block::kVelocity:
      return {L::kVelocityXy, L::kVelocityXy, L::kVelocityZ, kNone};
    case Block::kInputs:
      return {L::kThrust, L::kAttitude, L::kAttitude, L::kAttitude};
    default:
      return {kNone, kNone, kNone, kNone};
  }
}

std::array<int, 4> ProcessLevels(Block b) {
  switch (b) {
    case Block::kPosition:
      return {L::kPositionProcess, L::kPositionProcess, L::kPositionProcess, kNone};
    case Block::kVelocity:
      return {L::kVelocityProcessXy, L::kVelocityProcessXy, L::kVelocityProcessZ, kNone};
    case Block::kForce:
      return {L::kForceProcessXy, L::kForceProcessXy, L::kForceProcessZ, kNone};
    case Block::kForceRate:
      return {L::kForceRateProcessXy, L::kForceRateProcessXy, L::kForceRateProcessZ, kNone};
    default:
      return {kNone, kNone, kNone, kNone};
  }
}

// Calls visit(entry, level) for each entry of a vector in `blocks` that has a level.
template <class Levels, class Visit>
void ForEachLevel(const std::vector<Block>& blocks, Levels levels_of, Visit visit) {
  int entry = 0;
  for (Block b : blocks) {
    const std::array<int, 4> levels = levels_of(b);
    for (int k = 0; k < EstimatorModel::BlockSize(b); ++k, ++entry) {
      if (levels[k] != kNone) visit(entry, levels[k]);
    }
  }
}

void CheckWeightSizes(const EstimatorOptions& options) {
  const int nx = options.model.StateCount(), ny = options.model.MeasurementCount();
  if (options.measurement_weight.size() != ny || options.process_weight.size() != nx) {
    throw std::invalid_argument("noise levels need the model's weights (" + std::to_string(ny) +
                                " measurement, " + std::to_string(nx) + " process), got " +
                                std::to_string(options.measurement_weight.size()) + " and " +
                                std::to_string(options.process_weight.size()));
  }
}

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
  CheckWeightSizes(options);
  NoiseLevels levels;
  // The first entry of each level sets it (x for the horizontal ones).
  std::array<bool, L::kCount> set{};
  auto take = [&levels, &set](const Eigen::VectorXd& weights) {
    return [&levels, &set, &weights](int entry, int level) {
      if (set[level]) return;
      levels[level] = 1.0 / std::sqrt(weights[entry]);
      set[level] = true;
    };
  };
  ForEachLevel(options.model.MeasurementBlocks(), MeasurementLevels,
               take(options.measurement_weight));
  ForEachLevel(options.model.StateBlocks(), ProcessLevels, take(options.process_weight));
  return levels;
}

EstimatorOptions WithNoiseLevels(const EstimatorOptions& options, const NoiseLevels& levels) {
  CheckWeightSizes(options);
  EstimatorOptions tuned = options;
  auto put = [&levels](Eigen::VectorXd* weights) {
    return [&levels, weights](int entry, int level) {
      (*weights)[entry] = 1.0 / (levels[level] * levels[level]);
    };
  };
  ForEachLevel(options.model.MeasurementBlocks(), MeasurementLevels,
               put(&tuned.measurement_weight));
  ForEachLevel(options.model.StateBlocks(), ProcessLevels, put(&tuned.process_weight));
  return tuned;
}

}  // namespace proxima

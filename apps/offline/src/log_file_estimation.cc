#include "proxima/offline/log_file_estimation.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "proxima/models/name_table.h"
#include "proxima/offline/estimator_config.h"

namespace proxima {
namespace {

const NameTable<AccelerometerUse> kAccelerometerUseNames = {{"auto", AccelerometerUse::kAuto},
                                                            {"on", AccelerometerUse::kOn},
                                                            {"off", AccelerometerUse::kOff}};

// The preset with the force model and the accelerometer this log gets.
EstimatorOptions PlanEstimator(const FlightLog& log, const std::string& path, double mass,
                               const LogFileEstimationOptions& options) {
  EstimatorOptions preset = EstimatorPreset(options.preset, mass);
  if (options.configure) options.configure(&preset);
  if (options.force_model) preset = WithForceModel(preset, *options.force_model);
  const bool has_accelerometer = LogHasSpecificForce(log);
  const bool use_accelerometer =
      options.accelerometer == AccelerometerUse::kOn ||
      (options.accelerometer == AccelerometerUse::kAuto && has_accelerometer &&
       preset.force_model == ForceModel::kRandomWalk);
  if (use_accelerometer && !has_accelerometer) {
    throw OptionError("accelerometer", "on, but " + path + " has no ax, ay, az columns");
  }
  if (use_accelerometer && preset.force_model != ForceModel::kRandomWalk) {
    throw OptionError("accelerometer", "the accelerometer model has a random-walk force, not " +
                                           ForceModelName(preset.force_model));
  }
  if (!use_accelerometer) return WithoutAccelerometer(preset);
  return preset.accelerometer ? preset : WithAccelerometer(preset);
}

}  // namespace

AccelerometerUse ParseAccelerometerUse(const std::string& name) {
  return ParseName(name, kAccelerometerUseNames, "accelerometer use");
}

std::string AccelerometerUseName(AccelerometerUse use) {
  return NameOf(use, kAccelerometerUseNames);
}

bool LogFileEstimationOptions::IsValid(std::string* error) const {
  const std::vector<std::string> presets = EstimatorPresetNames();
  if (std::find(presets.begin(), presets.end(), preset) == presets.end()) {
    *error = "preset: '" + preset + "' is not one of the estimator presets";
    return false;
  }
  if (!(rate >= 0.0)) {
    *error = "rate: must be >= 0 Hz (0 = every sample)";
    return false;
  }
  if (iterations < 0) {
    *error = "iterations: must be >= 0 (0 = the preset's)";
    return false;
  }
  if (tune_only && !tune) {
    *error = "tune_only: needs tune";
    return false;
  }
  if (vehicle.mass && !(*vehicle.mass > 0.0)) {
    *error = "mass: must be > 0 kg";
    return false;
  }
  return limits.IsValid(error);
}

LogFileEstimate EstimatePreparedLog(PreparedLog prepared, const std::string& path,
                                    const LogFileEstimationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (!prepared.mass) {
    throw OptionError("mass",
                      "the vehicle mass is unknown: give a mass, a vehicle file with one, or a "
                      "'# mass_kg: KG' line in the log");
  }
  LogFileEstimate result;
  result.path = path;
  result.mass = *prepared.mass;
  result.options = options;
  result.options.configure = nullptr;
  result.options.progress = nullptr;
  result.preset = PlanEstimator(prepared.log, path, result.mass, options);
  result.estimator_options = result.preset;

  const double linear_drag = prepared.vehicle.linear_drag;
  if (options.tune) {
    LogTuningOptions t;
    t.base = result.preset;
    if (options.force_model) t.tuning.force_models = {result.preset.force_model};
    t.mass = result.mass;
    t.linear_drag = linear_drag;
    t.rate = options.rate;
    t.limits = options.limits;
    result.tuning = TuneEstimator(prepared.log, t);
    result.estimator_options = result.tuning->options;
  }
  if (!options.tune_only) {
    LogEstimationOptions o;
    o.estimator = options.estimator;
    o.mode = options.mode;
    o.rate = options.rate;
    o.limits = options.limits;
    o.linear_drag = linear_drag;
    o.mass = result.mass;
    o.estimator_options = result.estimator_options;
    if (options.iterations > 0) o.estimator_options.max_iterations = options.iterations;
    o.estimator_options.compute_covariance = true;
    o.progress = options.progress;
    result.estimation = EstimateLog(prepared.log, o);
  }
  result.prepared = std::move(prepared);
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

LogFileEstimate EstimateLogFile(const std::string& path, const LogFileEstimationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  LogFileEstimate result = EstimatePreparedLog(
      PrepareFlightLog(path, options.vehicle, /*need_thrust=*/true), path, options);
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void WriteTunedConfig(const LogFileEstimate& estimate, const std::string& path) {
  if (!estimate.tuning || !estimate.tuning->tuning.usable()) {
    throw std::runtime_error("the tuning failed: nothing written");
  }
  WriteEstimatorConfig(path, estimate.tuning->options, {{"tune", "none"}},
                       {"proxima estimate --tune-only: the noise model fitted to " + estimate.path +
                            " (" + NoiseTuningStatusName(estimate.tuning->tuning.status) + ")",
                        "reuse with: proxima estimate LOG --config " + path});
}

}  // namespace proxima

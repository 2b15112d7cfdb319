#include "proxima/offline/log_file_estimation.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "proxima/models/name_table.h"
#include "proxima/models/string_printf.h"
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
  const std::string conflict = EstimatorModel{preset.model.force_model, true}.Conflict();
  const bool use_accelerometer =
      options.accelerometer == AccelerometerUse::kOn ||
      (options.accelerometer == AccelerometerUse::kAuto && has_accelerometer && conflict.empty());
  if (use_accelerometer && !has_accelerometer) {
    throw OptionError("accelerometer", "on, but " + path + " has no ax, ay, az columns");
  }
  if (use_accelerometer && !conflict.empty()) throw OptionError("accelerometer", conflict);
  if (!use_accelerometer) return WithoutAccelerometer(preset);
  return preset.model.accelerometer ? preset : WithAccelerometer(preset);
}

// The drag's origin when the tuning fitted it (what WriteTunedConfig keeps).
constexpr char kTunedDragOrigin[] = "the tuning";

// Whether the tuning failed because every force model it fitted put a
// level on its ceiling.
bool NoForceModelFits(const LogTuningResult& tuned) {
  const std::vector<ForceModelFit>& fits = tuned.tuning.fits;
  return !tuned.tuning.usable() && std::any_of(fits.begin(), fits.end(), [](const auto& f) {
    return f.fitted && !f.levels_on_ceiling.empty();
  });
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
  const std::vector<double>& time = prepared.log.Column("t");
  if (time.size() > 1 && time.back() > time.front()) {
    result.log_rate = static_cast<double>(time.size() - 1) / (time.back() - time.front());
  }
  result.preset = PlanEstimator(prepared.log, path, result.mass, options);
  result.estimator_options = result.preset;

  // The rotor drag: given, the vehicle's, or fitted by the tuning.
  bool fit_drag = false;
  switch (options.drag.source) {
    case DragChoice::Source::kNone:
      break;
    case DragChoice::Source::kGiven:
      result.drag = options.drag.given;
      result.drag_origin = "--drag";
      break;
    case DragChoice::Source::kAuto:
      if (prepared.vehicle_given && !prepared.vehicle.drag.IsZero()) {
        result.drag = prepared.vehicle.drag;
        result.drag_origin = prepared.vehicle_origin;
      } else {
        fit_drag = options.tune;
      }
      break;
  }
  auto tune = [&](const EstimatorOptions& base) {
    LogTuningOptions t;
    t.base = base;
    if (options.force_model) t.tuning.force_models = {base.model.force_model};
    t.mass = result.mass;
    t.drag = result.drag;
    t.tuning.fit_drag = fit_drag;
    t.rate = options.rate;
    t.interval_input = options.interval_input;
    t.limits = options.limits;
    t.tuning.parallel = options.parallel_tuning;
    return TuneEstimator(prepared.log, t);
  };
  bool tuned = false;  // the estimate runs with a tuned noise model
  if (options.tune) {
    result.tuning = tune(result.preset);
    // With the accelerometer the tuner fits the force's random walk only
    // (the model the accelerometer needs); where that does not fit the log,
    // the other force models, without the accelerometer. Where nothing fits,
    // the tuning says why and the estimate uses the preset.
    if (NoForceModelFits(*result.tuning) && result.preset.model.accelerometer &&
        options.accelerometer == AccelerometerUse::kAuto) {
      LogTuningResult without = tune(WithoutAccelerometer(result.preset));
      if (without.tuning.usable()) {
        result.guard.push_back(
            result.tuning->tuning.messages.front() +
            "; with the accelerometer's model: tuned and estimated without it, the " +
            ForceModelName(without.tuning.force_model) + " model by BIC");
        result.preset = WithoutAccelerometer(result.preset);
        result.tuning = std::move(without);
      }
    }
    result.estimator_options = result.tuning->options;
    tuned = result.tuning->tuning.usable();
  }
  const RotorDrag untuned_drag = result.drag;
  if (tuned && fit_drag && !result.tuning->tuning.drag.IsZero()) {
    result.drag = result.tuning->tuning.drag;
    result.drag_origin = kTunedDragOrigin;
  }
  if (!options.tune_only) {
    LogEstimationOptions o;
    o.estimator = options.estimator;
    o.mode = options.mode;
    o.rate = options.rate;
    o.interval_input = options.interval_input;
    o.limits = options.limits;
    o.drag = result.drag;
    o.mass = result.mass;
    auto estimate = [&](const EstimatorOptions& estimator_options) {
      o.estimator_options = estimator_options;
      if (options.iterations > 0) o.estimator_options.max_iterations = options.iterations;
      o.estimator_options.compute_covariance = true;
      return EstimateLog(prepared.log, o);
    };
    o.progress = options.progress;
    result.estimation = estimate(result.estimator_options);
    // A tuned model must not make the estimator fail where the preset does not.
    const LogEstimationSummary& s = result.estimation->summary;
    if (tuned && s.solver_failures > std::max(5, s.steps / 100)) {
      o.progress = nullptr;
      o.drag = untuned_drag;
      LogEstimationResult with_preset = estimate(result.preset);
      const int preset_failures = with_preset.summary.solver_failures;
      if (preset_failures < s.solver_failures) {
        result.guard.push_back(StringPrintf(
            "the tuned model failed %d of %d steps, the preset %s %d: the estimate uses the "
            "preset",
            s.solver_failures, s.steps, options.preset.c_str(), preset_failures));
        result.estimator_options = result.preset;
        result.estimation = std::move(with_preset);
        result.drag = untuned_drag;
        if (untuned_drag.IsZero()) result.drag_origin.clear();
      }
    }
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
  // A fitted drag goes with the levels fitted with it.
  // So are the inputs it was tuned with (held: for a real-time estimator).
  std::vector<std::pair<std::string, std::string>> flat = {
      {"tune", "none"}, {"interval-input", IntervalInputName(estimate.options.interval_input)}};
  if (estimate.drag_origin == kTunedDragOrigin) {
    flat.emplace_back("drag", DragChoiceName({DragChoice::Source::kGiven, estimate.drag}));
  }
  WriteEstimatorConfig(path, estimate.tuning->options, flat,
                       {"proxima estimate --tune-only: the noise model fitted to " + estimate.path +
                            " (" + NoiseTuningStatusName(estimate.tuning->tuning.status) + ")",
                        "reuse with: proxima estimate LOG --config " + path});
}

}  // namespace proxima

#ifndef PROXIMA_OFFLINE_LOG_FILE_ESTIMATION_H_
#define PROXIMA_OFFLINE_LOG_FILE_ESTIMATION_H_

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "proxima/estimation/estimator_options.h"
#include "proxima/estimation/force_estimator.h"
#include "proxima/offline/log_estimation.h"
#include "proxima/offline/log_preparation.h"
#include "proxima/offline/log_tuning.h"
#include "proxima/offline/plausibility.h"

namespace proxima {

/// An option of a job that cannot hold for this input, e.g. the
/// accelerometer asked for on a log without ax, ay, az. `option` is the
/// field's name in the options struct; what() is "option: rule".
class OptionError : public std::invalid_argument {
 public:
  OptionError(const std::string& option, const std::string& rule)
      : std::invalid_argument(option + ": " + rule), option_(option), rule_(rule) {}
  const std::string& option() const { return option_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string option_, rule_;
};

/// Whether the estimator uses the log's accelerometer (ax, ay, az).
enum class AccelerometerUse {
  kAuto,  ///< where the log has it and the force model is the random walk
  kOn,
  kOff,
};
/// "auto", "on", "off"; throws std::invalid_argument.
AccelerometerUse ParseAccelerometerUse(const std::string& name);
std::string AccelerometerUseName(AccelerometerUse use);

/// Where the estimate's rotor drag comes from (`--drag`).
struct DragChoice {
  enum class Source {
    kAuto,   ///< the vehicle's where it has one, else fitted by the tuning (none untuned)
    kNone,   ///< no rotor drag in the model
    kGiven,  ///< `given`
  };
  Source source = Source::kAuto;
  RotorDrag given;
};
/// "auto", "none", "K" (both coefficients) or "KH,KV" (horizontal,
/// vertical) [N s/m]; throws std::invalid_argument with the rule.
DragChoice ParseDragChoice(const std::string& text);
/// The text ParseDragChoice reads back.
std::string DragChoiceName(const DragChoice& choice);

/// Everything `proxima estimate` does to a log, from one set of options.
struct LogFileEstimationOptions {
  /// The vehicle and its mass; the one mass of the job (a log's
  /// `# mass_kg` line where neither is given).
  VehicleSource vehicle;
  /// EstimatorPreset's name: default, fast, paper, paper-inverse.
  std::string preset = "default";
  /// Applied to the preset for the log's mass before anything else, e.g. a
  /// config file's `estimator:` section.
  std::function<void(EstimatorOptions*)> configure;
  EstimatorKind estimator = EstimatorKind::kMhe;
  EstimationMode mode = EstimationMode::kFilter;
  /// Estimator rate; 0 (the default) uses every sample
  /// (LogEstimationOptions::rate) [Hz].
  double rate = 0.0;
  /// What each interval holds, in the tuning and the estimate.
  IntervalInput interval_input = IntervalInput::kMean;
  /// Solver iterations per step; 0 keeps the preset's (or the tuning's).
  int iterations = 0;
  /// Fit the noise model to the log first (TuneEstimator).
  bool tune = true;
  /// The force's dynamics; none: the tuning chooses by BIC (without tuning,
  /// the preset's).
  std::optional<ForceModel> force_model;
  AccelerometerUse accelerometer = AccelerometerUse::kAuto;
  DragChoice drag;
  PlausibilityLimits limits;
  /// Stop after the tuning (LogFileEstimate::estimation stays empty).
  bool tune_only = false;
  /// Fit the force models in parallel threads (one per model); off where
  /// logs already run in parallel (a batch's workers), so as not to
  /// oversubscribe the cores.
  bool parallel_tuning = true;
  /// Called with the fraction of the estimate done, now and then.
  std::function<void(double)> progress;

  /// A known preset, rate >= 0, iterations >= 0, valid limits, tune_only
  /// only with tune; else false with the rule in *error ("field: rule").
  bool IsValid(std::string* error) const;
};

/// What EstimateLogFile did, with its report.
struct LogFileEstimate {
  std::string path;  ///< the log, as given
  /// The log read and prepared (thrust in newtons), its notes (ULog
  /// conversion, thrust source) and where the mass came from.
  PreparedLog prepared;
  double mass = 0.0;      ///< [kg]
  double log_rate = 0.0;  ///< the log's own rows per second [Hz]
  /// The preset for this mass with `configure`, the force model and the
  /// accelerometer applied: what the tuning started from.
  EstimatorOptions preset;
  std::optional<LogTuningResult> tuning;  ///< with `tune`
  /// The rotor drag in the estimate's model, and where it came from ("the
  /// vehicle file PATH", "--drag", "the tuning", or empty for none).
  RotorDrag drag;
  std::string drag_origin;
  /// What protected the estimate from the tuning: a level the data pushed
  /// to its ceiling (the model does not fit: tuned again without the
  /// accelerometer's model when it was chosen for the log, else the
  /// preset), or a tuned model that made the estimator fail more often
  /// than the preset (then the preset's estimate). One line each.
  std::vector<std::string> guard;
  /// The options the estimate ran with (the tuning's when it was usable).
  EstimatorOptions estimator_options;
  std::optional<LogEstimationResult> estimation;  ///< without `tune_only`
  LogFileEstimationOptions options;               ///< as given (no callbacks)
  double wall_time = 0.0;                         ///< the whole job [s]

  /// The report `proxima estimate` prints: the plan, the tuning, the
  /// accelerometer, and the run's steps, rates, solve times and RMS error.
  std::string FullReport() const;
  /// One line: log, model, tuning status, steps, failures, RMS error.
  std::string BriefReport() const;
};

/// Plans and runs the estimate of an already prepared log: the preset for
/// its mass, `configure`, the force model and the accelerometer (the log's
/// when it has one and the model allows it), the tuning, the estimate.
/// Throws OptionError for an option this log cannot meet (no mass, the
/// accelerometer on without ax, ay, az), std::invalid_argument for invalid
/// options.
LogFileEstimate EstimatePreparedLog(PreparedLog prepared, const std::string& path,
                                    const LogFileEstimationOptions& options);

/// Reads a v1 CSV or PX4 ULog (PrepareFlightLog, thrust needed) and runs
/// EstimatePreparedLog. Throws InputError for a malformed or unusable log.
LogFileEstimate EstimateLogFile(const std::string& path, const LogFileEstimationOptions& options);

/// Writes the estimator options `estimate` chose (the tuned ones, or the
/// preset where its guard rejected them) as a config file that
/// `proxima estimate --config` (and estimate(config=) in Python) reads back,
/// without tuning again. Throws std::runtime_error when the tuning failed
/// (nothing to write) or the file cannot be written.
void WriteTunedConfig(const LogFileEstimate& estimate, const std::string& path);

/// The report of a tuning (the lines FullReport prints for it), against the
/// preset it started from.
std::string TuningReport(const LogTuningResult& tuned, const EstimatorOptions& preset,
                         const std::string& preset_name);

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_LOG_FILE_ESTIMATION_H_

#ifndef PROXIMA_OFFLINE_LOG_FILE_CALIBRATION_H_
#define PROXIMA_OFFLINE_LOG_FILE_CALIBRATION_H_

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "proxima/calibration/calibration.h"
#include "proxima/offline/log_preparation.h"
#include "proxima/offline/plausibility.h"

namespace proxima {

/// Everything `proxima calibrate` does to its logs, from one set of options.
struct LogFileCalibrationOptions {
  /// The starting vehicle (geometry, a first thrust model) and the mass.
  VehicleSource vehicle;
  /// What is fitted; the rest is held at the vehicle's values.
  std::vector<CalibrationParameter> fit = {CalibrationParameter::kMaxThrust,
                                           CalibrationParameter::kThrustCurve};
  /// Applied after the vehicle's values, in this order: held values,
  /// priors (mean, standard deviation), bounds of fitted ones (low, high).
  std::map<CalibrationParameter, double> fixed;
  std::map<CalibrationParameter, std::pair<double, double>> priors;
  std::map<CalibrationParameter, std::pair<double, double>> bounds;
  /// Payload each log carried on top of the mass, one per log, or none [kg].
  std::vector<double> payloads;
  /// Objective, algorithm, segments, noise levels, limits; its parameter
  /// specs are set from the fields above.
  CalibrationOptions settings;
  /// Only T_max from the first log's hover throttle, no fit.
  bool hover_shortcut = false;
  /// Samples beyond these are left out of the fit (they cut its segments),
  /// as `estimate` leaves them out; the thrust's limit applies to a log in
  /// newtons, with the known mass.
  PlausibilityLimits limits;
};

/// What CalibrateLogFiles did, with its report.
struct LogFileCalibration {
  std::vector<std::string> paths;
  CalibrationOptions options;  ///< as fitted: every parameter's spec
  CalibrationResult result;
  /// The first log's hover throttle and the T_max it gives, when it hovers.
  std::optional<double> hover_throttle;
  std::optional<CalibrationResult> shortcut;
  bool used_shortcut = false;      ///< the result is the shortcut (no fit)
  std::string mass_origin;         ///< where the mass came from ("" when fitted)
  VehicleParameters start;         ///< the vehicle the fit started from
  std::vector<std::string> notes;  ///< what reading the logs did
  /// What the plausibility limits left out: "PATH: DescribeSkipped", a line
  /// per kind and log.
  std::vector<std::string> skipped;

  /// The report `proxima calibrate` prints: the plan, the hover shortcut,
  /// each parameter with its uncertainty and how it entered, correlations,
  /// the fit and the solver; a failure's reason.
  std::string FullReport() const;
  /// Why no vehicle file should be written (a fit that failed, cannot be
  /// identified, or is poor without `force_write`); nullopt to write it.
  std::optional<std::string> ReasonNotToWrite(bool force_write) const;
  /// The vehicle with the calibrated values (CalibratedVehicle).
  VehicleParameters Vehicle() const;
  /// The vehicle file's comment lines: the logs and each fitted value.
  std::vector<std::string> VehicleFileComments() const;
};

/// Fits the options' parameters to prepared logs (Calibrate, or the hover
/// shortcut). Throws OptionError (log_file_estimation.h) for what these
/// logs cannot meet (a payload count, an unknown mass not fitted, no hover
/// for the shortcut) and std::invalid_argument for invalid options. A fit
/// that fails is a status in the result, not an exception.
LogFileCalibration CalibratePreparedLogs(const std::vector<PreparedLog>& logs,
                                         const std::vector<std::string>& paths,
                                         const LogFileCalibrationOptions& options);

/// Reads the logs (PrepareFlightLog; throttle suffices) and calibrates.
LogFileCalibration CalibrateLogFiles(const std::vector<std::string>& paths,
                                     const LogFileCalibrationOptions& options);

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_LOG_FILE_CALIBRATION_H_

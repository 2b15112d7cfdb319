#include "proxima/offline/log_file_calibration.h"

#include <cmath>
#include <limits>

#include "log_samples.h"
#include "proxima/calibration/vehicle_calibration.h"
#include "proxima/datasets/input_error.h"
#include "proxima/offline/log_file_estimation.h"

namespace proxima {

LogFileCalibration CalibratePreparedLogs(const std::vector<PreparedLog>& logs,
                                         const std::vector<std::string>& paths,
                                         const LogFileCalibrationOptions& options) {
  if (logs.empty() || logs.size() != paths.size()) {
    throw std::invalid_argument("logs: give at least one, with its path");
  }
  if (!options.payloads.empty() && options.payloads.size() != logs.size()) {
    throw OptionError("payloads", "give one payload per log (" + std::to_string(logs.size()) + ")");
  }
  const PreparedLog& first = logs.front();
  LogFileCalibration c;
  c.paths = paths;
  c.start = first.vehicle;
  for (const PreparedLog& log : logs)
    c.notes.insert(c.notes.end(), log.notes.begin(), log.notes.end());
  CalibrationOptions& o = c.options;
  o = options.settings;
  for (ParameterSpec& spec : o.parameters) spec.fit = false;
  for (const CalibrationParameter p : options.fit) o[p].fit = true;
  const bool fit_mass = o[CalibrationParameter::kMass].fit;
  if (!first.mass && !fit_mass) {
    throw OptionError("mass",
                      "the vehicle mass is unknown: give a mass, a vehicle file or a "
                      "'# mass_kg:' line, or fit it with a prior or a second log with a "
                      "known payload");
  }
  if (!fit_mass) c.mass_origin = first.mass_origin;
  StartFromVehicle(first.vehicle, first.mass, &o);
  for (const auto& [p, value] : options.fixed) {
    o[p].fit = false;
    o[p].value = value;
  }
  for (const auto& [p, prior] : options.priors) {
    o[p].value = prior.first;
    o[p].prior_sigma = prior.second;
  }
  for (const auto& [p, bound] : options.bounds) {
    o[p].lower = bound.first;
    o[p].upper = bound.second;
  }
  // The hover-throttle shortcut: T_max from the hover throttle, the first
  // guess of the fit unless the vehicle gave one.
  c.shortcut = HoverShortcut(first.log, o);
  if (c.shortcut) {
    c.hover_throttle = HoverThrottle(first.log, o[CalibrationParameter::kThrustCurve].value);
    if (!first.vehicle.thrust_model.IsSet()) {
      o[CalibrationParameter::kMaxThrust].value =
          c.shortcut->value(CalibrationParameter::kMaxThrust);
    }
  }
  if (options.hover_shortcut) {
    if (!c.shortcut) {
      throw InputError(paths.front(), 0, 0,
                       "too little flight in the log for the hover shortcut (at least 3 s "
                       "airborne, 0.4 m or more below any ceiling)");
    }
    c.result = *c.shortcut;
    c.used_shortcut = true;
    return c;
  }
  std::string error;
  if (!o.IsValid(&error) || !options.limits.IsValid(&error)) throw std::invalid_argument(error);
  // Rows beyond the limits become holes (a NaN roll: every fit needs the
  // attitude, on a multi-rate log's rows between fixes too), which cut the
  // fit's segments as a dropped frame does; only such logs are copied.
  std::vector<FlightLog> with_holes;
  with_holes.reserve(logs.size());  // `fitted` points into it
  std::vector<CalibrationLog> fitted;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    std::vector<unsigned char> flags = internal::FindImplausible(
        logs[i].log, options.limits, first.mass.value_or(std::numeric_limits<double>::infinity()));
    for (unsigned char& f : flags) f &= ~internal::kSpecificForce;  // not used by the fit
    const std::vector<SkippedSamples> skipped =
        internal::DescribeImplausible(flags, options.limits, "left out of the fit");
    const FlightLog* log = &logs[i].log;
    if (!skipped.empty()) {
      std::vector<double> roll = log->Column("roll");
      for (std::size_t r = 0; r < flags.size(); ++r) {
        if (flags[r]) roll[r] = std::nan("");
      }
      with_holes.push_back(*log);
      with_holes.back().SetColumn("roll", std::move(roll));
      log = &with_holes.back();
    }
    for (const SkippedSamples& kind : skipped) {
      c.skipped.push_back(paths[i] + ": " + DescribeSkipped(kind));
    }
    fitted.push_back({log, paths[i], options.payloads.empty() ? 0.0 : options.payloads[i]});
  }
  c.result = Calibrate(fitted, o);
  return c;
}

LogFileCalibration CalibrateLogFiles(const std::vector<std::string>& paths,
                                     const LogFileCalibrationOptions& options) {
  std::vector<PreparedLog> logs;
  for (const std::string& path : paths) {
    logs.push_back(PrepareFlightLog(path, options.vehicle, /*need_thrust=*/false));
  }
  return CalibratePreparedLogs(logs, paths, options);
}

std::optional<std::string> LogFileCalibration::ReasonNotToWrite(bool force_write) const {
  if (result.status == CalibrationStatus::kNotIdentifiable ||
      (result.status == CalibrationStatus::kPoorFit && !force_write)) {
    return "no vehicle file written: " + result.message;
  }
  if (result.status == CalibrationStatus::kPoorFit) return std::nullopt;
  if (!result.IsUsable()) return "calibration failed: " + result.message;
  return std::nullopt;
}

VehicleParameters LogFileCalibration::Vehicle() const {
  return CalibratedVehicle(start, result, options);
}

std::vector<std::string> LogFileCalibration::VehicleFileComments() const {
  std::vector<std::string> comments = {"written by proxima calibrate from"};
  for (const std::string& path : paths) comments.push_back("  " + path);
  for (const std::string& line : FittedParameterLines(result, options)) comments.push_back(line);
  return comments;
}

}  // namespace proxima

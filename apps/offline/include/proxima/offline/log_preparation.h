#ifndef PROXIMA_OFFLINE_LOG_PREPARATION_H_
#define PROXIMA_OFFLINE_LOG_PREPARATION_H_

#include <optional>
#include <string>
#include <vector>

#include "proxima/datasets/flight_log.h"
#include "proxima/datasets/input_error.h"
#include "proxima/datasets/read_flight_log.h"
#include "proxima/models/vehicle_parameters.h"

namespace proxima {

/// What is known of the vehicle that flew a log, each with where it came
/// from (for messages: a file name, "the command line").
struct VehicleSource {
  std::optional<VehicleParameters> vehicle;  ///< mass, drag, thrust model
  std::string vehicle_origin;
  std::optional<double> mass;  ///< overrides the vehicle's [kg]
  std::string mass_origin;
};

/// A log ready for estimation or calibration: in the v1 schema, with the
/// vehicle and mass that go with it and, where they can be had, newtons.
struct PreparedLog {
  FlightLog log;
  VehicleParameters vehicle;  ///< the source's, else the defaults
  bool vehicle_given = false;
  std::string vehicle_origin;
  /// The source's mass, else its vehicle's, else the log's `# mass_kg`.
  std::optional<double> mass;
  std::string mass_origin;
  /// What was done to read it (the ULog conversion, where thrust came
  /// from), one line each.
  std::vector<std::string> notes;
};

/// The log has throttle only and nothing turns it into newtons.
class UnknownThrustError : public InputError {
 public:
  /// `mass_would_help`: the log has a hover throttle, so a mass would do.
  UnknownThrustError(const std::string& file, const std::string& rule, bool mass_would_help)
      : InputError(file, 0, 0, rule), mass_would_help_(mass_would_help) {}
  bool mass_would_help() const { return mass_would_help_; }

 private:
  bool mass_would_help_;
};

/// Reads a v1 CSV or a PX4 ULog (ReadFlightLog) and resolves the mass and
/// the thrust: a log with `throttle` but no `thrust` gets `thrust` from the
/// vehicle's thrust model, else, with a mass and a hover throttle in the
/// log's metadata (PX4), from F = m g u / u_hover (linear, as PX4's
/// THR_MDL_FAC linearises it). With `need_thrust` and neither, throws
/// UnknownThrustError; other bad input throws its InputError.
PreparedLog PrepareFlightLog(const std::string& path, const VehicleSource& source,
                             bool need_thrust);

/// The same for a log already read (ReadFlightLog); `path` names it in
/// errors and notes.
PreparedLog PrepareFlightLog(FlightLogRead read, const std::string& path,
                             const VehicleSource& source, bool need_thrust);

}  // namespace proxima

#endif  // PROXIMA_OFFLINE_LOG_PREPARATION_H_

#include "proxima/offline/log_preparation.h"

#include <cmath>
#include <cstdio>

#include "proxima/datasets/flight_log_schema.h"
#include "proxima/models/constants.h"

namespace proxima {
namespace {

void AddThrust(const ThrustModel& model, FlightLog* log) {
  const std::vector<double>& throttle = log->Column("throttle");
  const std::vector<double>* voltage =
      log->HasColumn("voltage") ? &log->Column("voltage") : nullptr;
  std::vector<double> thrust(throttle.size());
  for (std::size_t r = 0; r < throttle.size(); ++r) {
    const double v = voltage ? (*voltage)[r] : 0.0;
    thrust[r] = model.Thrust(throttle[r], std::isfinite(v) ? v : 0.0);
  }
  log->SetColumn("thrust", std::move(thrust));
}

// The thrust model that turns throttle into newtons, if there is one.
std::optional<ThrustModel> ThrustModelFor(const PreparedLog& prepared, std::string* note) {
  if (prepared.vehicle.thrust_model.IsSet()) {
    *note = "thrust from the thrust model of " + prepared.vehicle_origin;
    return prepared.vehicle.thrust_model;
  }
  const std::optional<double> hover = prepared.log.MetadataNumber(kHoverThrottleMetadataKey);
  if (!prepared.mass || !hover || !(*hover > 0.0 && *hover < 1.0)) return std::nullopt;
  ThrustModel model;
  model.max_thrust = *prepared.mass * kGravity / *hover;
  model.curve = 0.0;
  char text[200];
  std::snprintf(text, sizeof(text),
                "thrust from the hover throttle %.3f (%s): F = m g u / u_hover = %.2f N x u; "
                "calibrate for better",
                *hover, prepared.log.Metadata("hover_throttle_source").value_or("log").c_str(),
                model.max_thrust);
  *note = text;
  return model;
}

}  // namespace

PreparedLog PrepareFlightLog(const std::string& path, const VehicleSource& source,
                             bool need_thrust) {
  return PrepareFlightLog(ReadFlightLog(path), path, source, need_thrust);
}

PreparedLog PrepareFlightLog(FlightLogRead read, const std::string& path,
                             const VehicleSource& source, bool need_thrust) {
  PreparedLog prepared;
  prepared.log = std::move(read.log);
  prepared.notes = std::move(read.notes);
  if (source.vehicle) {
    prepared.vehicle = *source.vehicle;
    prepared.vehicle_given = true;
    prepared.vehicle_origin = source.vehicle_origin;
  }
  if (source.mass) {
    prepared.mass = source.mass;
    prepared.mass_origin = source.mass_origin;
  } else if (source.vehicle) {
    prepared.mass = source.vehicle->mass;
    prepared.mass_origin = source.vehicle_origin;
  } else if (const auto m = prepared.log.MetadataNumber(kMassMetadataKey)) {
    prepared.mass = *m;
    prepared.mass_origin = "the log's # mass_kg line";
  }
  if (!prepared.log.HasColumn("thrust")) {
    std::string note;
    if (const std::optional<ThrustModel> model = ThrustModelFor(prepared, &note)) {
      AddThrust(*model, &prepared.log);
      prepared.notes.push_back(note);
      // A throttle is a command: the thrust it maps to is a set-point.
      if (prepared.log.thrust_source() == ThrustSource::kUnknown) {
        prepared.log.SetMetadata(kThrustSourceMetadataKey, "setpoint");
      }
    } else if (need_thrust && !prepared.mass) {
      throw UnknownThrustError(path,
                               "log has 'throttle' but no 'thrust' column: give a thrust model "
                               "(the vehicle's throttle_max_thrust and throttle_curve, e.g. "
                               "from calibration) or, for a PX4 log with a hover throttle, the "
                               "mass",
                               prepared.log.MetadataNumber(kHoverThrottleMetadataKey).has_value());
    } else if (need_thrust) {
      throw UnknownThrustError(
          path,
          "the log cannot yield thrust in newtons: it has a throttle but no hover throttle to "
          "scale it (no hover_thrust_estimate, no MPC_THR_HOVER, and too little flight above "
          "idle to estimate it; a fixed-wing log has none of them), so the mass alone does not "
          "help: give a thrust model (the vehicle's throttle_max_thrust and throttle_curve, e.g. "
          "from calibration)",
          false);
    }
  }
  return prepared;
}

}  // namespace proxima

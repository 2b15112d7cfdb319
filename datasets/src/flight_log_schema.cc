#include "proxima/datasets/flight_log_schema.h"

namespace proxima {

const std::vector<ColumnSpec>& RequiredLogColumns() {
  static const std::vector<ColumnSpec> columns = {
      {"t", "s", "time, strictly increasing"},
      {"x", "m", "position, world frame, z up"},
      {"y", "m", ""},
      {"z", "m", ""},
      {"vx", "m/s", "velocity, world frame"},
      {"vy", "m/s", ""},
      {"vz", "m/s", ""},
      {"roll", "rad", "ZYX Euler angles, body forward-left-up"},
      {"pitch", "rad", ""},
      {"yaw", "rad", ""},
      {"thrust", "N", "commanded collective thrust"},
  };
  return columns;
}

const std::vector<ColumnSpec>& OptionalLogColumns() {
  static const std::vector<ColumnSpec> columns = {
      {"throttle", "-", "normalised collective throttle, 0..1"},
      {"voltage", "V", "battery voltage"},
      {"current", "A", "battery current"},
      {"fx_true", "N", "true external force, world frame (simulation only)"},
      {"fy_true", "N", ""},
      {"fz_true", "N", ""},
      {"ceiling_distance", "m", "vehicle top to ceiling (simulation only)"},
      {"ax", "m/s^2", "accelerometer: body specific force, forward-left-up, +g on z at rest"},
      {"ay", "m/s^2", ""},
      {"az", "m/s^2", ""},
      {"wx", "rad/s", "gyro: body rates, forward-left-up"},
      {"wy", "rad/s", ""},
      {"wz", "rad/s", ""},
  };
  return columns;
}

const std::vector<MeasurementChannel>& MeasurementChannels() {
  static const std::vector<MeasurementChannel> channels = {
      {"position", {"x", "y", "z"}},
      {"velocity", {"vx", "vy", "vz"}},
      {"specific force", {"ax", "ay", "az"}},
      {"body rates", {"wx", "wy", "wz"}},
  };
  return channels;
}

std::optional<ThrustSource> ParseThrustSource(const std::string& value) {
  if (value == "setpoint") return ThrustSource::kSetpoint;
  if (value == "measured") return ThrustSource::kMeasured;
  return std::nullopt;
}

const MeasurementChannel* ChannelOfColumn(const std::string& column) {
  for (const MeasurementChannel& channel : MeasurementChannels()) {
    for (const char* c : channel.columns) {
      if (column == c) return &channel;
    }
  }
  return nullptr;
}

}  // namespace proxima

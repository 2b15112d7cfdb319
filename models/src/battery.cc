#include "proxima/models/battery.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace proxima {

bool PowerModelParameters::IsValid(std::string* error) const {
  if (!(coefficient >= 0.0) || !(exponent > 0.0) || !(avionics >= 0.0)) {
    *error = "power model needs coefficient >= 0, exponent > 0 and avionics >= 0";
    return false;
  }
  return true;
}

double PowerModelParameters::RotorPower(double thrust) const {
  return coefficient * std::pow(std::max(thrust, 0.0), exponent);
}

bool BatteryParameters::IsValid(std::string* error) const {
  if (cells < 1) {
    *error = "battery cells must be >= 1, got " + std::to_string(cells);
    return false;
  }
  if (soc_table.size() < 2 || soc_table.size() != cell_ocv_table.size()) {
    *error = "battery soc_table and cell_ocv_table must have the same size >= 2";
    return false;
  }
  for (size_t i = 1; i < soc_table.size(); ++i) {
    if (!(soc_table[i] > soc_table[i - 1])) {
      *error = "battery soc_table must be strictly increasing";
      return false;
    }
  }
  if (!(internal_resistance > 0.0) || !(capacity > 0.0)) {
    *error = "battery internal_resistance and capacity must be > 0";
    return false;
  }
  if (!(initial_soc >= 0.0 && initial_soc <= 1.0)) {
    *error = "battery initial_soc must be in [0, 1], got " + std::to_string(initial_soc);
    return false;
  }
  return true;
}

Battery::Battery(BatteryParameters parameters)
    : parameters_(std::move(parameters)), soc_(parameters_.initial_soc) {
  std::string error;
  if (!parameters_.IsValid(&error)) throw std::invalid_argument(error);
}

double Battery::OpenCircuitVoltage() const {
  const auto& s = parameters_.soc_table;
  const auto& v = parameters_.cell_ocv_table;
  const double soc = std::clamp(soc_, s.front(), s.back());
  const size_t hi = std::max<size_t>(1, std::upper_bound(s.begin(), s.end(), soc) - s.begin());
  const size_t i = std::min(hi, s.size() - 1);
  const double w = (soc - s[i - 1]) / (s[i] - s[i - 1]);
  return parameters_.cells * (v[i - 1] + w * (v[i] - v[i - 1]));
}

BatteryReading Battery::Draw(double power, double dt) {
  const double ocv = OpenCircuitVoltage();
  const double r = parameters_.internal_resistance;
  const double max_power = ocv * ocv / (4.0 * r);
  BatteryReading reading;
  reading.overloaded = power > max_power;
  const double p = std::clamp(power, 0.0, max_power);
  // Smaller root of R I^2 - OCV I + P = 0.
  reading.current = (ocv - std::sqrt(ocv * ocv - 4.0 * r * p)) / (2.0 * r);
  reading.voltage = ocv - r * reading.current;
  soc_ = std::max(0.0, soc_ - reading.current * dt / (3600.0 * parameters_.capacity));
  reading.soc = soc_;
  return reading;
}

}  // namespace proxima

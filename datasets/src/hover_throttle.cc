#include "proxima/datasets/hover_throttle.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "proxima/models/constants.h"
#include "proxima/models/thrust_model.h"

namespace proxima {
namespace {

constexpr double kIdleThrottle = 0.02;
constexpr double kMinStretch = 1.0;  // [s]
constexpr double kMaxGap = 0.25;     // [s]

}  // namespace

std::optional<double> AirborneThrottle(const std::vector<double>& throttle) {
  std::vector<double> flying;
  for (double v : throttle) {
    if (std::isfinite(v) && v > kIdleThrottle) flying.push_back(v);
  }
  if (flying.empty()) return std::nullopt;
  const std::size_t high = flying.size() * 99 / 100;
  std::nth_element(flying.begin(), flying.begin() + high, flying.end());
  return 0.5 * flying[high];
}

std::optional<HoverThrottleEstimate> EstimateHoverThrottle(const FlightLog& log,
                                                           const HoverThrottleOptions& options) {
  for (const char* c : {"t", "throttle", "vz", "roll", "pitch"}) {
    if (!log.HasColumn(c)) return std::nullopt;
  }
  const auto& t = log.Column("t");
  const auto& u = log.Column("throttle");
  const auto& vz = log.Column("vz");
  const auto& roll = log.Column("roll");
  const auto& pitch = log.Column("pitch");
  const std::vector<double>* specific_force = log.HasColumn("az") ? &log.Column("az") : nullptr;
  const std::vector<double>* ceiling =
      log.HasColumn("ceiling_distance") ? &log.Column("ceiling_distance") : nullptr;
  const ThrustModel map{1.0, options.curve, 0.0};  // thrust over T_max
  const std::optional<double> airborne = AirborneThrottle(u);
  if (!airborne) return std::nullopt;
  const double threshold = *airborne;

  // Sums over the airborne stretches: sum N(u) c dt, sum dt, and the vz change.
  double thrust_integral = 0.0, time = 0.0, velocity_change = 0.0;
  // Over the rows with the accelerometer: sum N(u) dt, sum az dt, sum dt.
  double map_thrust_integral = 0.0, specific_force_integral = 0.0, specific_force_time = 0.0;
  const std::size_t n = t.size();
  std::size_t begin = 0;
  while (begin < n) {
    std::size_t end = begin;
    // vz may be empty on a multi-rate log's accelerometer rows.
    auto usable = [&](std::size_t k) {
      return std::isfinite(u[k]) && u[k] > threshold && std::isfinite(roll[k]) &&
             std::isfinite(pitch[k]) &&
             (!ceiling || !((*ceiling)[k] < options.min_ceiling_distance));
    };
    if (!usable(begin)) {
      ++begin;
      continue;
    }
    while (end + 1 < n && usable(end + 1) && t[end + 1] - t[end] <= kMaxGap) ++end;
    // The stretch between its first and last velocity samples.
    std::size_t first = begin, last = end;
    while (first < end && !std::isfinite(vz[first])) ++first;
    while (last > first && !std::isfinite(vz[last])) --last;
    if (t[last] - t[first] >= kMinStretch && std::isfinite(vz[first])) {
      for (std::size_t k = first; k < last; ++k) {
        const double dt = t[k + 1] - t[k];
        const double thrust = NormalizedThrust(options.curve, u[k]);
        thrust_integral += thrust * std::cos(roll[k]) * std::cos(pitch[k]) * dt;
        time += dt;
        if (specific_force && std::isfinite((*specific_force)[k])) {
          map_thrust_integral += thrust * dt;
          specific_force_integral += (*specific_force)[k] * dt;
          specific_force_time += dt;
        }
      }
      velocity_change += vz[last] - vz[first];
    }
    begin = end + 1;
  }
  if (time < options.min_airborne_time) return std::nullopt;
  // The accelerometer where it covers most of the flight.
  const bool accelerometer = specific_force_time > 0.5 * time;
  // N(u_hover), the hover's thrust over T_max, then its throttle.
  const double hover_thrust =
      accelerometer ? kGravity * map_thrust_integral / specific_force_integral
                    : kGravity * thrust_integral / (velocity_change + kGravity * time);
  const double hover = map.Throttle(hover_thrust, 0.0);
  if (!(hover > 0.0 && hover < 1.0)) return std::nullopt;
  return HoverThrottleEstimate{hover, time, accelerometer};
}

}  // namespace proxima

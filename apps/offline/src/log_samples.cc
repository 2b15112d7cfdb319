#include "log_samples.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>

#include "proxima/datasets/flight_log_schema.h"
#include "proxima/models/constants.h"
#include "proxima/models/string_printf.h"

namespace proxima::internal {
namespace {

void Bind(const FlightLog& log, const char* const (&names)[3],
          const std::vector<double>* (&columns)[3]) {
  for (int i = 0; i < 3; ++i) columns[i] = &log.Column(names[i]);
}

}  // namespace

LogSamples::LogSamples(const FlightLog& log, double rate, const PlausibilityLimits& limits,
                       double mass, IntervalInput interval_input, double max_gap)
    : time_(&log.Column("t")), limits_(limits) {
  Bind(log, {"x", "y", "z"}, position_);
  Bind(log, {"vx", "vy", "vz"}, velocity_);
  if (log.HasColumn("ax") && log.HasColumn("ay") && log.HasColumn("az")) {
    Bind(log, {"ax", "ay", "az"}, specific_force_);
  }
  const char* const inputs[] = {"thrust", "roll", "pitch", "yaw"};
  for (int i = 0; i < 4; ++i) {
    inputs_[i] = &log.Column(inputs[i]);
    for (std::size_t r = 0; r < time_->size(); ++r) {
      if (!std::isfinite((*inputs_[i])[r])) {
        throw std::invalid_argument("data row " + std::to_string(r + 1) +
                                    " (t = " + std::to_string((*time_)[r]) + " s) has no " +
                                    inputs[i] + ": the inputs are needed on every row");
      }
    }
  }
  if (log.HasColumn("throttle")) throttle_ = &log.Column("throttle");
  for (std::size_t r = 0; r < time_->size(); ++r) {
    multi_rate_ = multi_rate_ || !Fresh(position_, r) || !Fresh(velocity_, r);
  }
  implausible_ = FindImplausible(log, limits, mass);
  double next = -std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < time_->size(); ++r) {
    const double t = (*time_)[r];
    const bool on_grid = !(rate > 0.0) || t >= next - 1e-9;
    const bool measured = multi_rate_ && (Fresh(position_, r) || Fresh(velocity_, r));
    if (!on_grid && !measured) continue;
    if (implausible_[r] & kAngle) continue;  // counted in skipped()
    rows_.push_back(r);
    if (rate > 0.0 && on_grid) next = std::max(next + 1.0 / rate, t + 0.5 / rate);
  }
  next_.resize(time_->size());
  for (std::size_t r = 0; r < next_.size(); ++r) next_[r] = r;
  if (interval_input != IntervalInput::kMean) return;
  for (std::size_t i = 0; i + 1 < rows_.size(); ++i) {
    const std::size_t r = rows_[i], n = rows_[i + 1];
    const double dt = (*time_)[n] - (*time_)[r];
    const bool saturated = throttle_ && (*throttle_)[n] >= kSaturatedThrottle;
    if (dt > 0.0 && dt <= max_gap && !(implausible_[n] & kThrust) && !saturated) next_[r] = n;
  }
}

bool LogSamples::Fresh(const std::vector<double>* const* channel, std::size_t row) const {
  return channel[0] && std::isfinite((*channel[0])[row]);
}

std::vector<unsigned char> FindImplausible(const FlightLog& log, const PlausibilityLimits& limits,
                                           double mass) {
  auto bound = [&log](std::initializer_list<const char*> names) {
    std::vector<const std::vector<double>*> columns;
    for (const char* name : names) {
      if (log.HasColumn(name)) columns.push_back(&log.Column(name));
    }
    return columns;
  };
  const struct {
    std::vector<const std::vector<double>*> columns;
    double limit;
    Implausible flag;
  } checks[] = {
      {bound({"x", "y", "z"}), limits.position, kPosition},
      {bound({"vx", "vy", "vz"}), limits.velocity, kVelocity},
      {bound({"ax", "ay", "az"}), limits.specific_force, kSpecificForce},
      {bound({"roll", "pitch", "yaw"}), limits.angle, kAngle},
  };
  const std::vector<double>* thrust = log.HasColumn("thrust") ? &log.Column("thrust") : nullptr;
  const double max_thrust = limits.thrust_in_weights * mass * kGravity;
  std::vector<unsigned char> flags(log.num_rows(), 0);
  for (std::size_t r = 0; r < flags.size(); ++r) {
    for (const auto& check : checks) {
      for (const std::vector<double>* c : check.columns) {
        if (std::abs((*c)[r]) > check.limit) flags[r] |= check.flag;  // NaN: absent
      }
    }
    if (thrust && ((*thrust)[r] < 0.0 || (*thrust)[r] > max_thrust)) flags[r] |= kThrust;
  }
  return flags;
}

std::vector<SkippedSamples> DescribeImplausible(const std::vector<unsigned char>& flags,
                                                const PlausibilityLimits& limits,
                                                const char* action) {
  // %g: a limit may be any positive double (1e300 switches one off).
  std::vector<SkippedSamples> kinds = {
      {StringPrintf("an implausible position (|x|, |y| or |z| > %g m)", limits.position),
       "position skipped",
       {}},
      {StringPrintf("an implausible velocity (a component beyond %g m/s)", limits.velocity),
       "velocity skipped",
       {}},
      {StringPrintf("an implausible specific force (a component beyond %g m/s^2)",
                    limits.specific_force),
       "accelerometer skipped",
       {}},
      {StringPrintf("an implausible thrust (< 0 or > %g m g)", limits.thrust_in_weights),
       "thrust left to the model",
       {}},
      {StringPrintf("an implausible attitude (an angle beyond %g rad)", limits.angle),
       "sample dropped",
       {}},
  };
  for (std::size_t r = 0; r < flags.size(); ++r) {
    for (int k = 0; k < 5; ++k) {
      if (flags[r] & (1u << k)) kinds[k].rows.push_back(r + 1);
    }
  }
  std::vector<SkippedSamples> found;
  for (SkippedSamples& kind : kinds) {
    if (kind.rows.empty()) continue;
    if (action) kind.action = action;
    found.push_back(std::move(kind));
  }
  return found;
}

std::vector<SkippedSamples> LogSamples::skipped() const {
  return DescribeImplausible(implausible_, limits_);
}

FlightSample LogSamples::At(std::size_t row) const {
  FlightSample s;
  const unsigned char implausible = implausible_[row];
  s.has_position = Fresh(position_, row) && !(implausible & kPosition);
  s.has_velocity = Fresh(velocity_, row) && !(implausible & kVelocity);
  s.has_specific_force = Fresh(specific_force_, row) && !(implausible & kSpecificForce);
  const std::size_t next = next_[row];
  for (int i = 0; i < 3; ++i) {
    if (s.has_position) s.position[i] = (*position_[i])[row];
    if (s.has_velocity) s.velocity[i] = (*velocity_[i])[row];
    if (s.has_specific_force) s.specific_force[i] = (*specific_force_[i])[row];
    // The interval's mean along the shortest difference (a yaw crossing pi).
    const double angle = (*inputs_[1 + i])[row];
    s.attitude[i] = angle + 0.5 * std::remainder((*inputs_[1 + i])[next] - angle, 2.0 * M_PI);
  }
  s.thrust = 0.5 * ((*inputs_[0])[row] + (*inputs_[0])[next]);
  s.thrust_reliable =
      !(implausible & kThrust) && (!throttle_ || !((*throttle_)[row] >= kSaturatedThrottle));
  return s;
}

ChannelRates LogSamples::rates() const {
  ChannelRates rates;
  if (rows_.size() < 2) return rates;
  const double duration = (*time_)[rows_.back()] - (*time_)[rows_.front()];
  int position = 0, velocity = 0, specific_force = 0;
  for (std::size_t r : rows_) {
    position += Fresh(position_, r);
    velocity += Fresh(velocity_, r);
    specific_force += Fresh(specific_force_, r);
  }
  rates.samples = (rows_.size() - 1) / duration;
  rates.position = position / duration;
  rates.velocity = velocity / duration;
  rates.specific_force = specific_force / duration;
  return rates;
}

}  // namespace proxima::internal

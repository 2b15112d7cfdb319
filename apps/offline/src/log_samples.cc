#include "log_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <stdexcept>
#include <string>

#include <cstdio>

#include "proxima/datasets/flight_log_schema.h"
#include "proxima/models/constants.h"

namespace proxima::internal {
namespace {

void Bind(const FlightLog& log, const char* const (&names)[3],
          const std::vector<double>* (&columns)[3]) {
  for (int i = 0; i < 3; ++i) columns[i] = &log.Column(names[i]);
}

}  // namespace

LogSamples::LogSamples(const FlightLog& log, double rate, const PlausibilityLimits& limits,
                       double mass)
    : time_(&log.Column("t")),
      limits_(limits),
      max_thrust_(limits.thrust_in_weights * mass * kGravity) {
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
  implausible_.resize(time_->size());
  for (std::size_t r = 0; r < time_->size(); ++r) implausible_[r] = Check(r);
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
}

bool LogSamples::Fresh(const std::vector<double>* const* channel, std::size_t row) const {
  return channel[0] && std::isfinite((*channel[0])[row]);
}

unsigned char LogSamples::Check(std::size_t row) const {
  auto beyond = [row](const std::vector<double>* const* channel, int count, double limit) {
    for (int i = 0; i < count; ++i) {
      if (channel[i] && std::abs((*channel[i])[row]) > limit) return true;  // NaN: absent
    }
    return false;
  };
  const double thrust = (*inputs_[0])[row];
  unsigned char flags = 0;
  if (beyond(position_, 3, limits_.position)) flags |= kPosition;
  if (beyond(velocity_, 3, limits_.velocity)) flags |= kVelocity;
  if (beyond(specific_force_, 3, limits_.specific_force)) flags |= kSpecificForce;
  if (thrust < 0.0 || thrust > max_thrust_) flags |= kThrust;
  if (beyond(inputs_ + 1, 3, limits_.angle)) flags |= kAngle;
  return flags;
}

std::vector<SkippedSamples> LogSamples::skipped() const {
  char limit[4][48];
  std::snprintf(limit[0], sizeof(limit[0]), "%g m", limits_.position);
  std::snprintf(limit[1], sizeof(limit[1]), "%g m/s", limits_.velocity);
  std::snprintf(limit[2], sizeof(limit[2]), "%g m/s^2", limits_.specific_force);
  std::snprintf(limit[3], sizeof(limit[3]), "%g rad", limits_.angle);
  std::vector<SkippedSamples> kinds = {
      {std::string("an implausible position (|x|, |y| or |z| > ") + limit[0] + ")",
       "position skipped",
       {}},
      {std::string("an implausible velocity (a component beyond ") + limit[1] + ")",
       "velocity skipped",
       {}},
      {std::string("an implausible specific force (a component beyond ") + limit[2] + ")",
       "accelerometer skipped",
       {}},
      {"an implausible thrust (< 0 or > " +
           std::to_string(static_cast<int>(limits_.thrust_in_weights)) + " m g)",
       "thrust left to the model",
       {}},
      {std::string("an implausible attitude (an angle beyond ") + limit[3] + ")",
       "sample dropped",
       {}},
  };
  for (std::size_t r = 0; r < implausible_.size(); ++r) {
    for (int k = 0; k < 5; ++k) {
      if (implausible_[r] & (1u << k)) kinds[k].rows.push_back(r + 1);
    }
  }
  std::vector<SkippedSamples> found;
  for (SkippedSamples& kind : kinds) {
    if (!kind.rows.empty()) found.push_back(std::move(kind));
  }
  return found;
}

FlightSample LogSamples::At(std::size_t row) const {
  FlightSample s;
  const unsigned char implausible = implausible_[row];
  s.has_position = Fresh(position_, row) && !(implausible & kPosition);
  s.has_velocity = Fresh(velocity_, row) && !(implausible & kVelocity);
  s.has_specific_force = Fresh(specific_force_, row) && !(implausible & kSpecificForce);
  for (int i = 0; i < 3; ++i) {
    if (s.has_position) s.position[i] = (*position_[i])[row];
    if (s.has_velocity) s.velocity[i] = (*velocity_[i])[row];
    if (s.has_specific_force) s.specific_force[i] = (*specific_force_[i])[row];
    s.attitude[i] = (*inputs_[1 + i])[row];
  }
  s.thrust = (*inputs_[0])[row];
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

#include "log_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <stdexcept>
#include <string>

#include "proxima/datasets/flight_log_schema.h"

namespace proxima::internal {
namespace {

void Bind(const FlightLog& log, const char* const (&names)[3],
          const std::vector<double>* (&columns)[3]) {
  for (int i = 0; i < 3; ++i) columns[i] = &log.Column(names[i]);
}

}  // namespace

LogSamples::LogSamples(const FlightLog& log, double rate) : time_(&log.Column("t")) {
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
        throw std::invalid_argument("data row " + std::to_string(r + 1) + " (t = " +
                                    std::to_string((*time_)[r]) + " s) has no " + inputs[i] +
                                    ": the inputs are needed on every row");
      }
    }
  }
  if (log.HasColumn("throttle")) throttle_ = &log.Column("throttle");
  for (std::size_t r = 0; r < time_->size(); ++r) {
    multi_rate_ = multi_rate_ || !Fresh(position_, r) || !Fresh(velocity_, r);
  }
  double next = -std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < time_->size(); ++r) {
    const double t = (*time_)[r];
    const bool on_grid = !(rate > 0.0) || t >= next - 1e-9;
    const bool measured = multi_rate_ && (Fresh(position_, r) || Fresh(velocity_, r));
    if (!on_grid && !measured) continue;
    rows_.push_back(r);
    if (rate > 0.0 && on_grid) next = std::max(next + 1.0 / rate, t + 0.5 / rate);
  }
}

bool LogSamples::Fresh(const std::vector<double>* const* channel, std::size_t row) const {
  return channel[0] && std::isfinite((*channel[0])[row]);
}

FlightSample LogSamples::At(std::size_t row) const {
  FlightSample s;
  s.has_position = Fresh(position_, row);
  s.has_velocity = Fresh(velocity_, row);
  s.has_specific_force = Fresh(specific_force_, row);
  for (int i = 0; i < 3; ++i) {
    if (s.has_position) s.position[i] = (*position_[i])[row];
    if (s.has_velocity) s.velocity[i] = (*velocity_[i])[row];
    if (s.has_specific_force) s.specific_force[i] = (*specific_force_[i])[row];
    s.attitude[i] = (*inputs_[1 + i])[row];
  }
  s.thrust = (*inputs_[0])[row];
  s.thrust_reliable = !throttle_ || !((*throttle_)[row] >= kSaturatedThrottle);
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

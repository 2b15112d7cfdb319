#include "log_samples.h"

#include <algorithm>
#include <limits>

namespace proxima::internal {

LogSamples::LogSamples(const FlightLog& log, double rate) : time_(&log.Column("t")) {
  for (const char* c : {"x", "y", "z", "vx", "vy", "vz", "thrust", "roll", "pitch", "yaw"}) {
    columns_.push_back(&log.Column(c));
  }
  double next = -std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < time_->size(); ++r) {
    const double t = (*time_)[r];
    if (rate > 0.0 && t < next - 1e-9) continue;
    rows_.push_back(r);
    if (rate > 0.0) next = std::max(next + 1.0 / rate, t + 0.5 / rate);
  }
}

LogSamples::Measurement LogSamples::At(std::size_t row) const {
  Measurement y;
  for (int i = 0; i < y.size(); ++i) y[i] = (*columns_[i])[row];
  return y;
}

}  // namespace proxima::internal

#ifndef PROXIMA_APPS_OFFLINE_SRC_LOG_SAMPLES_H_
#define PROXIMA_APPS_OFFLINE_SRC_LOG_SAMPLES_H_

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "proxima/datasets/flight_log.h"

namespace proxima::internal {

/// The rows of a v1 log an estimator running at `rate` sees, with their
/// measurement vectors y = [x, y, z, vx, vy, vz, thrust, roll, pitch, yaw].
class LogSamples {
 public:
  using Measurement = Eigen::Matrix<double, 10, 1>;

  /// Rows: the first at or after each tick of a grid at `rate` (every row
  /// for 0). Throws LogFormatError if a measurement column is missing.
  LogSamples(const FlightLog& log, double rate);

  const std::vector<std::size_t>& rows() const { return rows_; }
  double Time(std::size_t row) const { return (*time_)[row]; }
  Measurement At(std::size_t row) const;

 private:
  const std::vector<double>* time_;
  std::vector<const std::vector<double>*> columns_;
  std::vector<std::size_t> rows_;
};

}  // namespace proxima::internal

#endif  // PROXIMA_APPS_OFFLINE_SRC_LOG_SAMPLES_H_

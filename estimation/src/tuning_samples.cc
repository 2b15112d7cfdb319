#include "tuning_samples.h"

#include <algorithm>
#include <cmath>

#include "proxima/models/constants.h"
#include "proxima/models/translational_model.h"

namespace proxima::internal {

TuningSamples::TuningSamples(const std::vector<double>& times,
                             const std::vector<TuningMeasurement>& measurements,
                             const NoiseTuningOptions& options)
    : options_(options) {
  samples_.reserve(times.size());
  const double per_mass = 1.0 / options.mass;
  for (size_t k = 0; k < times.size(); ++k) {
    const TuningMeasurement& y = measurements[k];
    const double thrust = y[6], roll = y[7], pitch = y[8], yaw = y[9];
    const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch),
                 sp = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
    // R = Rz(yaw) Ry(pitch) Rx(roll) (y[6..9] are an input u); the body z
    // axis (its third column) and that axis' angle derivatives.
    double r[9];
    BodyToWorld(y.data() + 6, r);
    const double body_z[3] = {r[2], r[5], r[8]};
    const double d_roll[3] = {-cy * sp * sr + sy * cr, -sy * sp * sr - cy * cr, -cp * sr};
    const double d_pitch[3] = {cy * cp * cr, sy * cp * cr, -sp * cr};
    const double d_yaw[3] = {-sy * sp * cr + cy * sr, cy * sp * cr + sy * sr, 0.0};
    Sample s;
    s.time = times[k];
    s.has_position = y.head<3>().allFinite();
    s.has_velocity = y.segment<3>(3).allFinite();
    s.has_specific_force = y.tail<3>().allFinite();
    for (int i = 0; i < 3; ++i) {
      s.position[i] = y[i];
      s.velocity[i] = y[3 + i];
      s.acceleration[i] = thrust * body_z[i] * per_mass - (i == 2 ? kGravity : 0.0);
      s.thrust_gain[i] = body_z[i] * body_z[i] * per_mass * per_mass;
      s.attitude_gain[i] = thrust * thrust * per_mass * per_mass *
                           (d_roll[i] * d_roll[i] + d_pitch[i] * d_pitch[i] + d_yaw[i] * d_yaw[i]);
      s.body_z[i] = body_z[i];
      s.specific_force[i] = r[3 * i] * y[10] + r[3 * i + 1] * y[11] + r[3 * i + 2] * y[12] -
                            thrust * body_z[i] * per_mass;
    }
    samples_.push_back(s);
  }
  const int n = static_cast<int>(samples_.size());
  int begin = 0;
  for (int k = 1; k <= n; ++k) {
    const bool ends =
        k == n || !(times[k] - times[k - 1] > 0.0) || times[k] - times[k - 1] > options.max_gap;
    if (!ends) continue;
    Run run{begin, k, begin};
    SetFirstCounted(&run);
    segments_.push_back(run);
    begin = k;
  }
  if (n <= options.max_samples || n < 2) {
    likelihood_runs_ = segments_;
    return;
  }
  // Chunks of chunk_duration at the log's mean rate, evenly spread.
  const double rate = (n - 1) / (samples_.back().time - samples_.front().time);
  const int chunk = std::clamp(static_cast<int>(options.chunk_duration * rate), 2, n);
  const int chunks = std::max(1, options.max_samples / chunk);
  for (int c = 0; c < chunks; ++c) {
    const int first =
        chunks == 1 ? 0 : static_cast<int>(static_cast<long>(n - chunk) * c / (chunks - 1));
    const int last = std::min(n, first + chunk);
    for (const Run& s : segments_) {
      Run run{std::max(first, s.begin), std::min(last, s.end), 0};
      if (run.end - run.begin < 2) continue;
      run.first_counted = run.begin;
      SetFirstCounted(&run);
      likelihood_runs_.push_back(run);
    }
  }
}

void TuningSamples::SetFirstCounted(Run* run) const {
  const double start = samples_[run->begin].time;
  while (run->first_counted < run->end &&
         samples_[run->first_counted].time < start + options_.burn_in) {
    ++run->first_counted;
  }
}

int TuningSamples::CountedSamples(const std::vector<Run>& runs) const {
  int counted = 0;
  for (const Run& run : runs) {
    for (int k = run.first_counted; k < run.end; ++k) {
      counted += samples_[k].has_position || samples_[k].has_velocity;
    }
  }
  return counted;
}

}  // namespace proxima::internal

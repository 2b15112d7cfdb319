#include "axis_kalman_likelihood.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "proxima/models/constants.h"

namespace proxima::internal {
namespace {

using L = NoiseLevels;
constexpr double kLog2Pi = 1.8378770664093453;
// 99.9 % quantile of the chi-square with 6 degrees of freedom.
constexpr double kChiSquare6Quantile999 = 22.458;

// Discrete map of one axis [p, v, F] over an interval h with drag c = d / m:
// p' = v, v' = a + F / m - c v, F' = 0, the input held.
struct AxisTransition {
  Eigen::Matrix3d a;
  Eigen::Vector3d b;  // the known acceleration's column
  AxisTransition(double h, double c, double mass) {
    double e, g1, g2;
    if (c * h < 1e-8) {
      e = 1.0 - c * h;
      g1 = h - 0.5 * c * h * h;
      g2 = 0.5 * h * h - c * h * h * h / 6.0;
    } else {
      e = std::exp(-c * h);
      g1 = (1.0 - e) / c;
      g2 = (h - g1) / c;
    }
    a << 1.0, g1, g2 / mass, 0.0, e, g1 / mass, 0.0, 0.0, 1.0;
    b << g2, g1, 0.0;
  }
};

// Running sums of the normalised innovations of one channel.
struct ChannelSums {
  double squares = 0.0, lagged = 0.0, previous = 0.0;
  long count = 0;
  bool has_previous = false;
  void Add(double n) {
    squares += n * n;
    if (has_previous) lagged += n * previous;
    previous = n;
    has_previous = true;
    ++count;
  }
};

}  // namespace

AxisKalmanLikelihood::AxisKalmanLikelihood(
    const std::vector<double>& times, const std::vector<TuningMeasurement>& measurements,
    const NoiseTuningOptions& options)
    : options_(options) {
  samples_.reserve(times.size());
  for (size_t k = 0; k < times.size(); ++k) {
    const TuningMeasurement& y = measurements[k];
    const double thrust = y[6], roll = y[7], pitch = y[8], yaw = y[9];
    const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch),
                 sp = std::sin(pitch), cy = std::cos(yaw), sy = std::sin(yaw);
    // The body z axis (third column of Rz Ry Rx) and its angle derivatives.
    const double body_z[3] = {cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr};
    const double d_roll[3] = {-cy * sp * sr + sy * cr, -sy * sp * sr - cy * cr, -cp * sr};
    const double d_pitch[3] = {cy * cp * cr, sy * cp * cr, -sp * cr};
    const double d_yaw[3] = {-sy * sp * cr + cy * sr, cy * sp * cr + sy * sr, 0.0};
    Sample s;
    s.time = times[k];
    const double per_mass = 1.0 / options.mass;
    for (int i = 0; i < 3; ++i) {
      s.position[i] = y[i];
      s.velocity[i] = y[3 + i];
      s.acceleration[i] = thrust * body_z[i] * per_mass - (i == 2 ? kGravity : 0.0);
      s.thrust_gain[i] = body_z[i] * body_z[i] * per_mass * per_mass;
      s.attitude_gain[i] =
          thrust * thrust * per_mass * per_mass *
          (d_roll[i] * d_roll[i] + d_pitch[i] * d_pitch[i] + d_yaw[i] * d_yaw[i]);
    }
    samples_.push_back(s);
  }
  const int n = static_cast<int>(samples_.size());
  int begin = 0;
  for (int k = 1; k <= n; ++k) {
    const bool ends = k == n || !(times[k] - times[k - 1] > 0.0) ||
                      times[k] - times[k - 1] > options.max_gap;
    if (!ends) continue;
    segments_.push_back({begin, k, begin});
    begin = k;
  }
  for (Run& run : segments_) {
    const double start = samples_[run.begin].time;
    while (run.first_counted < run.end &&
           samples_[run.first_counted].time < start + options.burn_in) {
      ++run.first_counted;
    }
  }
  likelihood_runs_ = Runs(segments_, options.max_samples);
}

std::vector<AxisKalmanLikelihood::Run> AxisKalmanLikelihood::Runs(
    const std::vector<Run>& segments, int max_samples) const {
  const int n = static_cast<int>(samples_.size());
  if (n <= max_samples || n < 2) return segments;
  // Chunks of chunk_duration at the log's mean rate, evenly spread.
  const double rate = (n - 1) / (samples_.back().time - samples_.front().time);
  const int chunk = std::max(2, static_cast<int>(options_.chunk_duration * rate));
  const int chunks = std::max(1, max_samples / chunk);
  std::vector<Run> runs;
  for (int c = 0; c < chunks; ++c) {
    const int first = chunks == 1 ? 0 : static_cast<int>(static_cast<long>(n - chunk) * c /
                                                          (chunks - 1));
    const int last = std::min(n, first + chunk);
    for (const Run& s : segments) {
      const int b = std::max(first, s.begin), e = std::min(last, s.end);
      if (e - b < 2) continue;
      Run run{b, e, b};
      while (run.first_counted < e &&
             samples_[run.first_counted].time < samples_[b].time + options_.burn_in) {
        ++run.first_counted;
      }
      runs.push_back(run);
    }
  }
  return runs;
}

int AxisKalmanLikelihood::CountedSamples(const std::vector<Run>& runs) const {
  int counted = 0;
  for (const Run& run : runs) counted += run.end - run.first_counted;
  return counted;
}

double AxisKalmanLikelihood::LogLikelihood(const NoiseLevels& levels,
                                           const std::vector<Run>& runs,
                                           NoiseTuningResult* check) const {
  const double mass = options_.mass;
  const double drag = options_.linear_drag / mass;
  const double thrust_variance = levels[L::kThrust] * levels[L::kThrust];
  const double attitude_variance = levels[L::kAttitude] * levels[L::kAttitude];
  const double initial_force_variance = std::pow(mass * kGravity, 2);
  auto square = [](double v) { return v * v; };
  struct AxisLevels {
    double position, velocity, position_q, velocity_q, force_q;
  };
  const AxisLevels axis_levels[2] = {
      {square(levels[L::kPositionXy]), square(levels[L::kVelocityXy]),
       square(levels[L::kPositionProcess]), square(levels[L::kVelocityProcessXy]),
       square(levels[L::kForceProcessXy])},
      {square(levels[L::kPositionZ]), square(levels[L::kVelocityZ]),
       square(levels[L::kPositionProcess]), square(levels[L::kVelocityProcessZ]),
       square(levels[L::kForceProcessZ])}};

  std::array<ChannelSums, 6> channels;
  long outliers = 0, checked = 0;
  double log_likelihood = 0.0;
  // The transition of the last interval length, reused while dt repeats.
  double cached_h = -1.0;
  AxisTransition transition(1.0, drag, mass);
  for (const Run& run : runs) {
    Eigen::Vector3d x[3];
    Eigen::Matrix3d p[3];
    for (int i = 0; i < 3; ++i) {
      const AxisLevels& l = axis_levels[i == 2];
      const Sample& s = samples_[run.begin];
      x[i] << s.position[i], s.velocity[i], 0.0;
      p[i] = Eigen::Vector3d(l.position, l.velocity, initial_force_variance).asDiagonal();
    }
    for (auto& c : channels) c.has_previous = false;
    for (int k = run.begin; k < run.end; ++k) {
      const Sample& s = samples_[k];
      const bool counted = k >= run.first_counted;
      double sample_nis = 0.0;
      for (int i = 0; i < 3; ++i) {
        const AxisLevels& l = axis_levels[i == 2];
        if (k > run.begin) {
          const Sample& previous = samples_[k - 1];
          const double h = s.time - previous.time;
          if (h != cached_h) {
            transition = AxisTransition(h, drag, mass);
            cached_h = h;
          }
          const double r = h / options_.dt;
          const double input_variance = previous.thrust_gain[i] * thrust_variance +
                                        previous.attitude_gain[i] * attitude_variance;
          x[i] = transition.a * x[i] + transition.b * previous.acceleration[i];
          p[i] = transition.a * p[i] * transition.a.transpose() +
                 input_variance * transition.b * transition.b.transpose();
          p[i].diagonal() += r * Eigen::Vector3d(l.position_q, l.velocity_q, l.force_q);
        }
        // Joint update with [p_i, v_i].
        const double e0 = s.position[i] - x[i][0], e1 = s.velocity[i] - x[i][1];
        const double s00 = p[i](0, 0) + l.position, s01 = p[i](0, 1),
                     s11 = p[i](1, 1) + l.velocity;
        const double det = s00 * s11 - s01 * s01;
        if (!(det > 0.0)) return -std::numeric_limits<double>::infinity();
        const double i00 = s11 / det, i01 = -s01 / det, i11 = s00 / det;
        if (counted) {
          const double quadratic = e0 * (i00 * e0 + i01 * e1) + e1 * (i01 * e0 + i11 * e1);
          log_likelihood -= 0.5 * (std::log(det) + quadratic + 2.0 * kLog2Pi);
          if (check) {
            // Sequentially whitened: position, then velocity given position.
            const double n0 = e0 / std::sqrt(s00);
            const double n1 = (e1 - s01 / s00 * e0) / std::sqrt(s11 - s01 * s01 / s00);
            channels[i].Add(n0);
            channels[3 + i].Add(n1);
            sample_nis += n0 * n0 + n1 * n1;
          }
        }
        // K = P H^T S^-1 (3 x 2); x += K e; P -= K H P.
        Eigen::Matrix<double, 3, 2> gain;
        for (int r = 0; r < 3; ++r) {
          gain(r, 0) = p[i](r, 0) * i00 + p[i](r, 1) * i01;
          gain(r, 1) = p[i](r, 0) * i01 + p[i](r, 1) * i11;
        }
        x[i] += gain * Eigen::Vector2d(e0, e1);
        const Eigen::Matrix<double, 2, 3> hp = p[i].topRows<2>();
        p[i] -= gain * hp;
        p[i] = 0.5 * (p[i] + p[i].transpose()).eval();
      }
      if (check && counted) {
        ++checked;
        outliers += sample_nis > kChiSquare6Quantile999;
      }
    }
  }
  if (check) {
    for (int c = 0; c < 6; ++c) {
      const ChannelSums& sums = channels[c];
      check->innovations[c].nis = sums.count ? sums.squares / sums.count : 0.0;
      check->innovations[c].autocorrelation =
          sums.squares > 0.0 ? sums.lagged / sums.squares : 0.0;
    }
    check->outlier_fraction = checked ? static_cast<double>(outliers) / checked : 0.0;
  }
  return log_likelihood;
}

}  // namespace proxima::internal

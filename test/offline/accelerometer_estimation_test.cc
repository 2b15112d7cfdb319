// The accelerometer channel on a log written as PX4 writes one: position and
// velocity at 10 Hz, the accelerometer at 250 Hz with a bias and noise, the
// attitude and the thrust setpoint on every row (the conversion interpolates
// PX4's attitude samples to the rows; on this slow flight that is exact to
// well below the accelerometer's noise).
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "proxima/estimation/estimator_options.h"
#include "proxima/models/constants.h"
#include "proxima/models/rotation.h"
#include "proxima/offline/log_estimation.h"
#include "proxima/offline/log_file_estimation.h"

namespace proxima {
namespace {

constexpr double kMass = 1.5;
constexpr double kPositionNoise = 0.02;          // [m], PX4's fused estimate
constexpr double kVelocityNoise = 0.05;          // [m/s]
constexpr double kSpecificForceNoise = 0.3;      // [m/s^2]
const Eigen::Vector3d kBias(0.25, -0.15, 0.35);  // [m/s^2]

Eigen::Vector3d TrueForce(double t) {
  return {0.6 * std::sin(2.0 * M_PI * 0.4 * t), 0.4 * std::sin(2.0 * M_PI * 0.25 * t + 1.0),
          0.5 * std::sin(2.0 * M_PI * 0.5 * t) - (t > 10.0 ? 1.0 : 0.0)};
}

// A PD-controlled flight along a slow circle (1 kHz truth, a command every
// 4 ms), logged as PX4 logs it.
FlightLog PX4LikeLog(unsigned seed, double duration = 25.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  FlightLog log;
  for (const char* c : {"t", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "thrust",
                        "ax", "ay", "az", "fx_true", "fy_true", "fz_true"}) {
    log.AddColumn(c);
  }
  Eigen::Vector3d p(0.0, 0.0, 1.0), v = Eigen::Vector3d::Zero();
  const double h = 1e-3;
  const int per_command = 4, per_position = 100;
  double thrust = kMass * kGravity;
  Eigen::Vector3d attitude(0.0, 0.0, 0.3);
  for (int k = 0; k * h < duration; ++k) {
    const double t = k * h;
    if (k % per_command == 0) {
      const Eigen::Vector3d reference(std::cos(0.3 * t), std::sin(0.3 * t),
                                      1.0 + 0.3 * std::sin(0.5 * t));
      const Eigen::Vector3d f =
          kMass * (4.0 * (reference - p) - 3.0 * v + Eigen::Vector3d(0.0, 0.0, kGravity));
      thrust = f.norm();
      const Eigen::Vector3d z = f / thrust;
      const double yaw = 0.3;
      // ZYX angles with this body z axis at the yaw.
      const double pitch = std::atan2(z.x() * std::cos(yaw) + z.y() * std::sin(yaw), z.z());
      const double roll = std::asin(z.x() * std::sin(yaw) - z.y() * std::cos(yaw));
      attitude = {roll, pitch, yaw};
    }
    const Eigen::Matrix3d r =
        QuaternionFromEulerZyx(attitude[0], attitude[1], attitude[2]).toRotationMatrix();
    const Eigen::Vector3d non_gravity = thrust * r.col(2) + TrueForce(t);
    if (k % per_command == 0) {
      const Eigen::Vector3d specific = r.transpose() * non_gravity / kMass + kBias;
      const Eigen::Vector3d force = TrueForce(t);
      const double nan = std::nan("");
      const bool fresh = k % per_position == 0;
      std::vector<double> row = {t};
      for (int i = 0; i < 3; ++i) row.push_back(fresh ? p[i] + kPositionNoise * normal(rng) : nan);
      for (int i = 0; i < 3; ++i) row.push_back(fresh ? v[i] + kVelocityNoise * normal(rng) : nan);
      row.insert(row.end(), {attitude[0], attitude[1], attitude[2], thrust});
      for (int i = 0; i < 3; ++i) row.push_back(specific[i] + kSpecificForceNoise * normal(rng));
      row.insert(row.end(), {force[0], force[1], force[2]});
      log.AppendRow(row);
    }
    const Eigen::Vector3d acceleration = non_gravity / kMass - Eigen::Vector3d(0.0, 0.0, kGravity);
    p += h * v + 0.5 * h * h * acceleration;
    v += h * acceleration;
  }
  return log;
}

// rate 0: every row, the accelerometer's 250 Hz.
LogEstimationOptions Options(bool accelerometer, double rate = 0.0) {
  LogEstimationOptions o;
  o.mass = kMass;
  o.rate = rate;
  EstimatorOptions e = DefaultEstimatorOptions(kMass);
  e.measurement_weight.head<3>().setConstant(1.0 / (kPositionNoise * kPositionNoise));
  e.measurement_weight.segment<3>(3).setConstant(1.0 / (kVelocityNoise * kVelocityNoise));
  if (accelerometer) e = WithAccelerometer(e, {kSpecificForceNoise, 1e-3, 0.5, 5.0});
  e.compute_covariance = true;
  o.estimator_options = e;
  return o;
}

double Rms(const double (&axes)[3]) {
  return std::sqrt((axes[0] * axes[0] + axes[1] * axes[1] + axes[2] * axes[2]) / 3.0);
}

TEST(AccelerometerEstimation, HalvesTheForceErrorOnAPX4LikeLog) {
  for (unsigned seed : {1u, 2u}) {
    const FlightLog log = PX4LikeLog(seed);
    const LogEstimationResult without = EstimateLog(log, Options(false));
    const LogEstimationResult with = EstimateLog(log, Options(true));
    ASSERT_TRUE(with.summary.has_truth);
    EXPECT_TRUE(with.summary.multi_rate);
    EXPECT_NEAR(with.summary.rates.position, 10.0, 0.1);
    EXPECT_NEAR(with.summary.rates.specific_force, 250.0, 1.0);
    EXPECT_EQ(with.summary.solver_failures, 0);
    const double rms_without = Rms(without.summary.rms_error);
    const double rms_with = Rms(with.summary.rms_error);
    std::printf("seed %u: force RMSE %.3f N without the accelerometer, %.3f N with it\n", seed,
                rms_without, rms_with);
    EXPECT_LT(rms_with, 0.5 * rms_without) << "seed " << seed;
  }
}

TEST(AccelerometerEstimation, RecoversTheBias) {
  const FlightLog log = PX4LikeLog(4);
  const LogEstimationResult result = EstimateLog(log, Options(true, 100.0));
  const FlightLog& e = result.estimate;
  const char* names[] = {"bx", "by", "bz"};
  for (int i = 0; i < 3; ++i) {
    // The mean over the last 10 s.
    const std::vector<double>& t = e.Column("t");
    const std::vector<double>& b = e.Column(names[i]);
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < b.size(); ++k) {
      if (t[k] > 15.0) {
        sum += b[k];
        ++n;
      }
    }
    std::printf("bias %s: %.4f m/s^2 (true %.4f)\n", names[i], sum / n, kBias[i]);
    EXPECT_NEAR(sum / n, kBias[i], 0.05) << names[i];
  }
}

// `proxima estimate` with its defaults (tuned, the accelerometer on) on the
// PX4-like log (40 s, 400 fixes to tune on; the estimate at 100 Hz to keep
// the study short): the tuner's filter measures the
// force with the accelerometer and has its bias, as the MHE that runs with
// the levels does, so the tuned estimate beats the preset's. (Tuned on the
// fixes alone, the levels let the velocity wander to explain the bias, and
// the estimate was 2.6 times the preset's error.)
TEST(AccelerometerEstimation, TheTunedEstimateBeatsThePresetOnAPX4LikeLog) {
  for (unsigned seed : {1u, 2u}) {
    PreparedLog prepared;
    prepared.log = PX4LikeLog(seed, 40.0);
    prepared.mass = kMass;
    LogFileEstimationOptions o;
    o.rate = 100.0;
    const LogFileEstimate tuned = EstimatePreparedLog(prepared, "px4like.csv", o);
    o.tune = false;
    const LogFileEstimate preset = EstimatePreparedLog(prepared, "px4like.csv", o);
    ASSERT_TRUE(tuned.tuning && tuned.tuning->tuning.usable()) << tuned.FullReport();
    ASSERT_TRUE(tuned.estimator_options.model.accelerometer);
    EXPECT_EQ(tuned.estimation->summary.solver_failures, 0);
    const double rms_tuned = Rms(tuned.estimation->summary.rms_error);
    const double rms_preset = Rms(preset.estimation->summary.rms_error);
    std::printf("seed %u: force RMSE tuned %.4f N, preset %.4f N\n", seed, rms_tuned, rms_preset);
    EXPECT_LT(rms_tuned, rms_preset) << tuned.FullReport();
  }
}

// A saturated throttle (1.0 for 3 s) whose implied thrust is 30 % too high:
// flagged, its thrust is left to the model and the force does not take the
// error; unflagged (no throttle column), the force takes it.
TEST(AccelerometerEstimation, ASaturatedThrottleIsNotMadeAForce) {
  FlightLog log = PX4LikeLog(5, 16.0);
  const std::vector<double>& t = log.Column("t");
  std::vector<double> thrust = log.Column("thrust");
  std::vector<double> throttle(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    const bool saturated = t[k] >= 12.0 && t[k] < 15.0;
    throttle[k] = saturated ? 1.0 : 0.5 * thrust[k] / (kMass * kGravity);
    if (saturated) thrust[k] *= 1.3;
  }
  log.SetColumn("thrust", thrust);
  const LogEstimationResult unflagged = EstimateLog(log, Options(true, 100.0));
  log.SetColumn("throttle", throttle);
  const LogEstimationResult flagged = EstimateLog(log, Options(true, 100.0));
  EXPECT_EQ(unflagged.summary.thrust_unreliable, 0);
  // Every estimated sample of the 3 s (the 100 Hz grid plus the position rows).
  const std::vector<double>& times = flagged.estimate.Column("t");
  EXPECT_EQ(
      flagged.summary.thrust_unreliable,
      std::count_if(times.begin(), times.end(), [](double v) { return v >= 12.0 && v < 15.0; }));
  EXPECT_GT(flagged.summary.thrust_unreliable, 300);
  auto saturated_error = [](const FlightLog& e) {
    const std::vector<double>& time = e.Column("t");
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < time.size(); ++k) {
      if (time[k] < 12.0 || time[k] >= 15.0) continue;
      for (const char* axis : {"x", "y", "z"}) {
        const double d =
            e.Column(std::string("f") + axis)[k] - e.Column(std::string("f") + axis + "_true")[k];
        sum += d * d;
      }
      n += 3;
    }
    return std::sqrt(sum / n);
  };
  const double with_flag = saturated_error(flagged.estimate);
  const double without_flag = saturated_error(unflagged.estimate);
  std::printf("force RMSE while saturated: %.3f N flagged, %.3f N unflagged\n", with_flag,
              without_flag);
  EXPECT_LT(with_flag, 0.5 * without_flag);
  const std::vector<double>& reliable = flagged.estimate.Column("thrust_reliable");
  EXPECT_EQ(std::count(reliable.begin(), reliable.end(), 0.0), flagged.summary.thrust_unreliable);
}

}  // namespace
}  // namespace proxima

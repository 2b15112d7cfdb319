// A set-point thrust: the rotors lag the command (80 ms motors) and give
// 5 % less than it says (a thrust-map error), so the force the log can
// reveal is the external force plus that thrust error. The tuned MHE must
// estimate it at least as well as the per-axis Kalman filter that takes
// the set-point as exact (axis_kalman_oracle.h).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "axis_kalman_oracle.h"
#include "estimation_family.h"
#include "proxima/offline/log_estimation.h"
#include "proxima/offline/log_tuning.h"

namespace proxima {
namespace {

using testing::FamilyFlight;

SimulationOptions SetpointFlight() {
  FamilyFlight f = testing::Flight("setpoint_lag", 1.4, 100, 5e-4, 5e-3, -1);
  f.turbulence = {1.0, 1.0, 0.5};
  SimulationOptions o = testing::FlightOptions(f);
  o.plant.vehicle.motor_time_constant = 0.08;
  o.delivered_thrust_scale = 0.95;
  return o;
}

// What a set-point log can reveal: every force but gravity and the
// commanded thrust, i.e. f*_true plus the rotors' shortfall along the thrust.
std::vector<Eigen::Vector3d> SetpointTruth(const FlightLog& log) {
  std::vector<Eigen::Vector3d> truth;
  for (size_t k = 0; k < log.num_rows(); ++k) {
    const Eigen::Vector3d direction = testing::ThrustDirection(
        log.Column("roll")[k], log.Column("pitch")[k], log.Column("yaw")[k]);
    truth.push_back(Eigen::Vector3d(log.Column("fx_true")[k], log.Column("fy_true")[k],
                                    log.Column("fz_true")[k]) +
                    (log.Column("thrust_true")[k] - log.Column("thrust")[k]) * direction);
  }
  return truth;
}

// Vector RMS error from 1 s on; `force(axis, row)`.
template <class Force>
double Rmse(const FlightLog& log, const std::vector<Eigen::Vector3d>& truth, Force force) {
  double sum = 0.0;
  int n = 0;
  for (size_t k = 0; k < truth.size(); ++k) {
    if (log.Column("t")[k] < 1.0) continue;
    for (int a = 0; a < 3; ++a) sum += std::pow(force(a, k) - truth[k][a], 2);
    ++n;
  }
  return std::sqrt(sum / n);
}

TEST(SetpointThrust, TunedMheMatchesAKalmanFilterThatTakesTheSetpointAsExact) {
  const SimulationOptions flight = SetpointFlight();
  const double mass = flight.plant.vehicle.mass;
  const FlightLog log = Simulate(flight).log;
  ASSERT_EQ(log.thrust_source(), ThrustSource::kSetpoint);
  const std::vector<Eigen::Vector3d> truth = SetpointTruth(log);

  const testing::AxisKalmanOracle oracle = testing::FitAxisKalmanOracle(log, mass);
  const double oracle_rmse = Rmse(log, truth, [&](int a, size_t k) { return oracle.force[a][k]; });

  LogTuningOptions tuning;
  tuning.base = DefaultEstimatorOptions(mass);
  tuning.mass = mass;
  const LogTuningResult setpoint = TuneEstimator(log, tuning);
  LogEstimationOptions o;
  o.estimator_options = setpoint.options;
  o.mass = mass;
  const FlightLog estimate = EstimateLog(log, o).estimate;
  const char* axes[3] = {"fx", "fy", "fz"};
  const double setpoint_rmse =
      Rmse(log, truth, [&](int a, size_t k) { return estimate.Column(axes[a])[k]; });
  std::printf(
      "RMS error against the set-point's force: oracle %.4f N, tuned MHE %.4f N (thrust noise "
      "held at %.3g N)\n",
      oracle_rmse, setpoint_rmse, setpoint.tuning.levels[NoiseLevels::kThrust]);

  ASSERT_TRUE(setpoint.tuning.usable());
  EXPECT_EQ(setpoint.tuning.levels[NoiseLevels::kThrust],
            DefaultNoiseTuningBounds(mass).lower[NoiseLevels::kThrust]);
  ASSERT_FALSE(setpoint.tuning.notes.empty());
  EXPECT_NE(setpoint.tuning.notes.back().find("set-point"), std::string::npos);
  EXPECT_LE(setpoint_rmse, oracle_rmse);
}

}  // namespace
}  // namespace proxima

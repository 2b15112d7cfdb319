#include "proxima/datasets/hover_throttle.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "proxima/models/constants.h"
#include "proxima/models/thrust_model.h"

namespace proxima {
namespace {

// A PX4-like log: idle on the ground, a flight of vertical and tilted
// manoeuvres with F = m g u / u_hover, idle again.
FlightLog Flight(double hover, double flight_time, unsigned seed) {
  FlightLog log;
  for (const char* c : {"t", "throttle", "vz", "roll", "pitch"}) log.AddColumn(c);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double dt = 0.02;
  double vz = 0.0;
  for (double t = 0.0; t < flight_time + 20.0; t += dt) {
    const bool flying = t > 10.0 && t < 10.0 + flight_time;
    const double roll = flying ? 0.3 * std::sin(0.8 * t) : 0.0;
    const double pitch = flying ? 0.2 * std::cos(0.5 * t) : 0.0;
    // The commanded vertical acceleration makes the climbs and descents.
    const double az = flying ? 2.0 * std::sin(1.3 * t) : 0.0;
    const double u = flying ? hover * (1.0 + az / kGravity) / (std::cos(roll) * std::cos(pitch)) +
                                  0.003 * noise(rng)
                            : 0.05;
    log.AppendRow({t, u, vz + 0.02 * noise(rng), roll, pitch});
    if (flying) vz += az * dt;
  }
  return log;
}

// With the accelerometer (az = g u / u_hover + noise) the estimate no longer needs the velocity: a
// vz that is all wrong changes nothing.
TEST(HoverThrottle, RecoveredFromTheSpecificForce) {
  for (double hover : {0.25, 0.36, 0.6}) {
    FlightLog log = Flight(hover, 60.0, 2);
    const std::vector<double>& u = log.Column("throttle");
    const std::vector<double>& roll = log.Column("roll");
    const std::vector<double>& pitch = log.Column("pitch");
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.3);
    std::vector<double> az(u.size()), vz(u.size());
    for (std::size_t k = 0; k < u.size(); ++k) {
      // Thrust along the body z axis over the mass (the true throttle's).
      az[k] = kGravity * u[k] / hover + noise(rng);
      vz[k] = 5.0 * std::sin(0.1 * k) + (roll[k] + pitch[k]);  // not the flight's
    }
    log.SetColumn("az", az);
    log.SetColumn("vz", vz);
    const auto estimate = EstimateHoverThrottle(log);
    ASSERT_TRUE(estimate.has_value());
    EXPECT_TRUE(estimate->from_specific_force);
    EXPECT_NEAR(estimate->throttle, hover, 0.005 * hover) << hover;
  }
}

TEST(HoverThrottle, RecoveredFromTheFlightNotTheGround) {
  for (double hover : {0.25, 0.36, 0.6}) {
    const auto estimate = EstimateHoverThrottle(Flight(hover, 60.0, 1));
    ASSERT_TRUE(estimate.has_value()) << hover;
    EXPECT_NEAR(estimate->throttle, hover, 0.01 * hover) << hover;
    EXPECT_NEAR(estimate->airborne_time, 60.0, 1.0);
  }
}

// A curved throttle map (PX4's THR_MDL_FAC): the log's throttles give the
// thrust N(u) = (1 - f) u + f u^2 the flight needs; read with that curve
// the hover is recovered, read as linear it is not.
TEST(HoverThrottle, RecoveredOnACurvedThrottleMap) {
  const double curve = 0.5, hover = 0.4;
  const ThrustModel map{1.0, curve, 0.0};
  const double hover_thrust = NormalizedThrust(curve, hover);
  FlightLog log = Flight(hover_thrust, 60.0, 4);  // linear in the thrust
  std::vector<double> u = log.Column("throttle");
  for (double& v : u) v = map.Throttle(v, 0.0);
  log.SetColumn("throttle", u);
  HoverThrottleOptions o;
  o.curve = curve;
  const auto estimate = EstimateHoverThrottle(log, o);
  ASSERT_TRUE(estimate.has_value());
  const double curved_error = std::abs(estimate->throttle - hover);
  const double linear_error = std::abs(EstimateHoverThrottle(log)->throttle - hover);
  std::printf("hover throttle %.4f: %.4f on the curve, %.4f read as linear\n", hover,
              estimate->throttle, EstimateHoverThrottle(log)->throttle);
  EXPECT_LT(curved_error, 0.002 * hover);
  EXPECT_GT(linear_error, 3.0 * curved_error);
}

// Rows close under a ceiling, where the same thrust takes less throttle,
// are left out when asked.
TEST(HoverThrottle, LeavesOutTheRowsCloseUnderACeiling) {
  const double hover = 0.36;
  FlightLog log = Flight(hover, 60.0, 5);
  const std::vector<double>& t = log.Column("t");
  std::vector<double> u = log.Column("throttle"), distance(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    distance[k] = t[k] > 40.0 && t[k] < 60.0 ? 0.05 : 2.0;
    if (distance[k] < 0.4) u[k] *= 0.8;  // the ceiling carries a fifth
  }
  log.SetColumn("throttle", u);
  log.SetColumn("ceiling_distance", distance);
  HoverThrottleOptions o;
  o.min_ceiling_distance = 0.4;
  const auto estimate = EstimateHoverThrottle(log, o);
  ASSERT_TRUE(estimate.has_value());
  EXPECT_NEAR(estimate->throttle, hover, 0.01 * hover);
  EXPECT_NEAR(estimate->airborne_time, 40.0, 1.0);
  EXPECT_GT(std::abs(EstimateHoverThrottle(log)->throttle - hover), 0.03 * hover);
}

TEST(HoverThrottle, TooLittleFlightOrNoThrottleGivesNothing) {
  EXPECT_FALSE(EstimateHoverThrottle(Flight(0.4, 2.0, 2)).has_value());
  FlightLog no_throttle;
  no_throttle.AddColumn("t");
  EXPECT_FALSE(EstimateHoverThrottle(no_throttle).has_value());
}

}  // namespace
}  // namespace proxima

// An aggressive flight written from its trajectory (differential flatness,
// no controller): a figure-8 whose speed builds up to 7.5 m/s with 45 m/s^2
// of horizontal acceleration and 78 deg of tilt in 20 s, under a velocity drag and
// slow sinusoidal forces, measured by motion capture and measured thrust.
// What the closed-loop family (estimation_family.h) never flies: attitudes
// where the thrust is nearly horizontal.
#ifndef PROXIMA_TEST_SUPPORT_AGGRESSIVE_FLIGHT_H_
#define PROXIMA_TEST_SUPPORT_AGGRESSIVE_FLIGHT_H_

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "proxima/datasets/flight_log.h"
#include "proxima/models/constants.h"

namespace proxima::testing {

inline constexpr double kAggressiveFlightMass = 0.77;  // [kg]

/// The log at `rate` [Hz] over `duration` [s], with fx_true, fy_true, fz_true.
inline FlightLog AggressiveFigureEight(double rate, double duration = 12.0, unsigned seed = 1) {
  constexpr double kAmplitudeX = 1.5, kAmplitudeY = 0.35;  // [m]
  const double m = kAggressiveFlightMass;
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  FlightLog log;
  for (const char* c : {"t", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "thrust",
                        "fx_true", "fy_true", "fz_true"}) {
    log.AddColumn(c);
  }
  log.SetMetadata("mass_kg", std::to_string(m));
  for (int k = 0; k < static_cast<int>(duration * rate); ++k) {
    const double t = k / rate;
    // Phase of the figure-8: its rate grows from 1 to 5 rad/s.
    const double decay = std::exp(-t / 3.0);
    const double phase = 5.0 * (t + 2.4 * (decay - 1.0));
    const double phase_rate = 5.0 * (1.0 - 0.8 * decay);
    const double phase_acceleration = 4.0 / 3.0 * decay;
    auto axis = [&](double amplitude, double n, double* p, double* v, double* a) {
      const double s = std::sin(n * phase), c = std::cos(n * phase);
      *p = amplitude * s;
      *v = amplitude * n * c * phase_rate;
      *a = amplitude * n * (c * phase_acceleration - n * s * phase_rate * phase_rate);
    };
    Eigen::Vector3d p, v, a;
    axis(kAmplitudeX, 1.0, &p.x(), &v.x(), &a.x());
    axis(kAmplitudeY, 2.0, &p.y(), &v.y(), &a.y());
    p.z() = 1.0 + 0.2 * std::sin(0.7 * t);
    v.z() = 0.14 * std::cos(0.7 * t);
    a.z() = -0.098 * std::sin(0.7 * t);
    const Eigen::Vector3d force(-0.25 * v.x() + 0.5 * std::sin(0.9 * t),
                                -0.25 * v.y() + 0.3 * std::cos(1.3 * t),
                                -0.1 * v.z() + 0.4 * std::sin(0.5 * t));
    const Eigen::Vector3d thrust_vector = m * (a + Eigen::Vector3d(0, 0, kGravity)) - force;
    const double thrust = thrust_vector.norm();
    const Eigen::Vector3d body_z = thrust_vector / thrust;
    // ZYX Euler angles with zero yaw: body z = (sin p cos r, -sin r, cos p cos r).
    const double roll = std::asin(-body_z.y());
    const double pitch = std::atan2(body_z.x(), body_z.z());
    auto noisy = [&](double value, double sigma) { return value + sigma * normal(rng); };
    std::vector<double> row = {t};
    for (int i = 0; i < 3; ++i) row.push_back(noisy(p[i], 1e-4));
    for (int i = 0; i < 3; ++i) row.push_back(noisy(v[i], 5e-3));
    for (double angle : {roll, pitch, 0.0}) row.push_back(noisy(angle, 3e-3));
    row.push_back(noisy(thrust, 0.02 * m * kGravity));
    for (int i = 0; i < 3; ++i) row.push_back(force[i]);
    log.AppendRow(row);
  }
  return log;
}

}  // namespace proxima::testing

#endif  // PROXIMA_TEST_SUPPORT_AGGRESSIVE_FLIGHT_H_

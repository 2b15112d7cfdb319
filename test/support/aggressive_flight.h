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
#include "proxima/models/rotor_drag.h"

namespace proxima::testing {

inline constexpr double kAggressiveFlightMass = 0.77;  // [kg]

/// The log at `rate` [Hz] over `duration` [s], with fx_true, fy_true, fz_true.
/// With `rotor_drag`, the drag is that body-frame one (RotorDragForce)
/// instead of the world-frame velocity drag, and the log has the body
/// specific force ax, ay, az (noise 0.05 m/s^2) too. The figure-8's phase
/// rate grows to `top_phase_rate` [rad/s] (5: 7.5 m/s and 78 deg).
inline FlightLog AggressiveFigureEight(double rate, double duration = 12.0, unsigned seed = 1,
                                       const RotorDrag* rotor_drag = nullptr,
                                       double top_phase_rate = 5.0) {
  constexpr double kAmplitudeX = 1.5, kAmplitudeY = 0.35;  // [m]
  const double m = kAggressiveFlightMass;
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  FlightLog log;
  for (const char* c : {"t", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "thrust",
                        "fx_true", "fy_true", "fz_true"}) {
    log.AddColumn(c);
  }
  if (rotor_drag) {
    for (const char* c : {"ax", "ay", "az"}) log.AddColumn(c);
  }
  log.SetMetadata("mass_kg", std::to_string(m));
  for (int k = 0; k < static_cast<int>(duration * rate); ++k) {
    const double t = k / rate;
    // Phase of the figure-8: its rate grows from a fifth of the top rate to it.
    const double decay = std::exp(-t / 3.0);
    const double phase = top_phase_rate * (t + 2.4 * (decay - 1.0));
    const double phase_rate = top_phase_rate * (1.0 - 0.8 * decay);
    const double phase_acceleration = top_phase_rate * 0.8 / 3.0 * decay;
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
    const Eigen::Vector3d slow(0.5 * std::sin(0.9 * t), 0.3 * std::cos(1.3 * t),
                               0.4 * std::sin(0.5 * t));
    Eigen::Vector3d force = slow - Eigen::Vector3d(0.25, 0.25, 0.1).cwiseProduct(v);
    Eigen::Vector3d thrust_vector = m * (a + Eigen::Vector3d(0, 0, kGravity)) - force;
    // A body-frame drag depends on the attitude the thrust sets: a few
    // fixed-point steps (the drag is small next to the thrust).
    for (int i = 0; rotor_drag && i < 20; ++i) {
      const Eigen::Vector3d thrust_axis = thrust_vector.normalized();
      Eigen::Vector3d drag;
      RotorDragForce(thrust_axis.data(), v.data(), rotor_drag->horizontal, rotor_drag->vertical,
                     drag.data());
      force = slow + drag;
      thrust_vector = m * (a + Eigen::Vector3d(0, 0, kGravity)) - force;
    }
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
    if (rotor_drag) {
      // The body frame's axes (columns of R, zero yaw) and the specific
      // force (thrust + external force) / m in them.
      const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch),
                   sp = std::sin(pitch);
      const Eigen::Vector3d body_x(cp, 0.0, -sp), body_y(sp * sr, cr, cp * sr);
      const Eigen::Vector3d specific = (thrust_vector + force) / m;
      for (const Eigen::Vector3d& body_axis : {body_x, body_y, body_z}) {
        row.push_back(noisy(body_axis.dot(specific), 0.05));
      }
    }
    log.AppendRow(row);
  }
  return log;
}

}  // namespace proxima::testing

#endif  // PROXIMA_TEST_SUPPORT_AGGRESSIVE_FLIGHT_H_

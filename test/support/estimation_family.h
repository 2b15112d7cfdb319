// A family of simulated flights for the estimator tests: vehicles of 0.5 to
// 3 kg, logs at 50 to 400 Hz, motion capture from 0.1 to 5 mm of noise,
// commanded or measured thrust, and steps, sinusoids, band-limited
// turbulence or a ceiling as the external force. Each flight knows the
// noise levels that made it.
#ifndef PROXIMA_TEST_SUPPORT_ESTIMATION_FAMILY_H_
#define PROXIMA_TEST_SUPPORT_ESTIMATION_FAMILY_H_

#include <cmath>
#include <ostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "proxima/closed_loop/simulation.h"
#include "proxima/estimation/noise_levels.h"
#include "proxima/estimation/noise_tuning.h"
#include "proxima/models/constants.h"

namespace proxima::testing {

/// A sinusoidal force: amplitude per axis [N] at a frequency [Hz].
struct Sinusoid {
  Eigen::Vector3d amplitude;
  double frequency;
};

struct FamilyFlight {
  std::string name;
  double mass;            // [kg]
  double rate;            // log and motion-capture rate [Hz]
  double position_noise;  // [m]
  double velocity_noise;  // [m/s]
  double thrust_noise;    // measured thrust's noise [N]; < 0: the setpoint is logged
  Eigen::Vector3d step = Eigen::Vector3d::Zero();  // at 6 s [N]
  std::vector<Sinusoid> sinusoids;
  Eigen::Vector3d turbulence = Eigen::Vector3d::Zero();  // rms per axis, 0.1-2 Hz [N]
  double ceiling_distance = -1.0;                        // >= 0: held this far below a ceiling [m]
  double duration = 12.0;                                // [s]
};

// gtest prints a flight by its name.
inline void PrintTo(const FamilyFlight& f, std::ostream* os) { *os << f.name; }

inline FamilyFlight Flight(std::string name, double mass, double rate, double position_noise,
                           double velocity_noise, double thrust_noise) {
  FamilyFlight f;
  f.name = std::move(name);
  f.mass = mass;
  f.rate = rate;
  f.position_noise = position_noise;
  f.velocity_noise = velocity_noise;
  f.thrust_noise = thrust_noise;
  return f;
}

inline std::vector<FamilyFlight> EstimationFamily() {
  std::vector<FamilyFlight> family(8);
  family[0] = Flight("f450_step", 1.4, 100, 2e-4, 5e-3, -1);
  family[0].step = {1.0, 0.0, -1.0};
  family[1] = Flight("light_sines", 0.5, 200, 1e-4, 2e-3, 0.05);
  family[1].sinusoids = {{{0.3, 0.0, 0.0}, 0.5}, {{0.0, 0.15, 0.0}, 1.0}, {{0.0, 0.0, 0.2}, 2.0}};
  family[2] = Flight("heavy_turbulence", 3.0, 50, 2e-3, 2e-2, -1);
  family[2].turbulence = {2.0, 2.0, 1.0};
  family[3] = Flight("fast_noisy", 1.0, 400, 5e-3, 5e-2, 0.2);
  family[3].sinusoids = {{{0.5, 0.0, 0.0}, 3.0}, {{0.0, 1.0, 0.0}, 0.1}};
  family[4] = Flight("ceiling_6cm", 1.4, 100, 1e-3, 1e-2, -1);
  family[4].ceiling_distance = 0.06;
  family[5] = Flight("mid_turbulence", 2.3, 250, 5e-4, 5e-3, -1);
  family[5].turbulence = {1.0, 1.0, 1.0};
  family[6] = Flight("small_steps", 0.8, 100, 3e-4, 3e-3, 0.04);
  family[6].step = {0.5, -0.3, 0.4};
  family[6].sinusoids = {{{0.2, 0.2, 0.0}, 1.0}};
  family[7] = Flight("slow_sines", 1.4, 50, 3e-3, 1e-2, -1);
  family[7].sinusoids = {{{1.0, 0.0, 0.0}, 1.0}, {{0.0, 0.0, 1.5}, 0.1}};
  return family;
}

/// Band-limited turbulence: per axis, 40 sinusoids evenly spread over
/// 0.1-2 Hz with random phases, scaled to the rms asked for.
inline std::function<Eigen::Vector3d(double)> Disturbance(const FamilyFlight& f, unsigned seed) {
  constexpr int kComponents = 40;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  std::vector<double> frequencies(kComponents), phases(3 * kComponents);
  for (int c = 0; c < kComponents; ++c) frequencies[c] = 0.1 + 1.9 * c / (kComponents - 1);
  for (double& p : phases) p = phase(rng);
  return [f, frequencies, phases](double t) {
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    if (t >= 6.0) force += f.step;
    for (const Sinusoid& s : f.sinusoids)
      force += s.amplitude * std::sin(2 * M_PI * s.frequency * t);
    for (int a = 0; a < 3; ++a) {
      // Each component of amplitude sqrt(2 / n) rms gives unit rms in all.
      const double scale = f.turbulence[a] * std::sqrt(2.0 / kComponents);
      for (int c = 0; c < kComponents && scale > 0.0; ++c) {
        force[a] += scale * std::sin(2 * M_PI * frequencies[c] * t + phases[a * kComponents + c]);
      }
    }
    return force;
  };
}

/// The closed-loop flight of a family member (PID, hovering, a 4 s climb
/// and a hold), with its vehicle scaled from the F450 by the mass.
inline SimulationOptions FlightOptions(const FamilyFlight& f, unsigned seed = 1) {
  SimulationOptions o;
  const double scale = f.mass / o.plant.vehicle.mass;
  o.plant.vehicle.mass = f.mass;
  o.plant.vehicle.inertia *= scale;
  o.plant.vehicle.max_rotor_thrust *= scale;
  o.pid.min_thrust = 0.15 * f.mass * kGravity;
  o.pid.max_thrust = 2.5 * f.mass * kGravity;
  o.duration = f.duration;
  o.controller_rate = f.rate;
  o.plant_rate = std::fmod(1000.0, f.rate) == 0.0 ? 1000.0 : 2000.0;
  o.mocap.rate = f.rate;
  o.mocap.position_noise = f.position_noise;
  o.mocap.velocity_noise = f.velocity_noise;
  o.mocap.seed = seed;
  o.log_rotor_thrust = f.thrust_noise >= 0.0;
  o.rotor_thrust_noise = std::max(0.0, f.thrust_noise);
  if (f.ceiling_distance >= 0.0) {
    o.approach.target_distance = f.ceiling_distance;
  } else {
    o.plant.proximity.ceiling_model = CeilingModel::kNone;
    o.plant.proximity.ground_effect = false;
  }
  o.plant.disturbance = Disturbance(f, seed);
  return o;
}

/// The noise levels that made a flight: the sensors' noise, the force's
/// own step-to-step change (per nominal interval dt, horizontal and
/// vertical), the tuner's floors where the simulator adds nothing.
inline NoiseLevels TrueNoiseLevels(const FamilyFlight& f, const SimulationOptions& o,
                                   const FlightLog& log, double dt = 0.01) {
  using L = NoiseLevels;
  const NoiseTuningBounds floors = DefaultNoiseTuningBounds(f.mass);
  NoiseLevels l = floors.lower;
  l[L::kPositionXy] = l[L::kPositionZ] = f.position_noise;
  l[L::kVelocityXy] = l[L::kVelocityZ] = f.velocity_noise;
  l[L::kAttitude] = o.mocap.attitude_noise;
  l[L::kThrust] = std::hypot(std::max(0.0, f.thrust_noise), floors.lower[L::kThrust]);
  const auto& t = log.Column("t");
  const char* axes[3] = {"fx_true", "fy_true", "fz_true"};
  double sums[2] = {0.0, 0.0};
  int counts[2] = {0, 0};
  for (int a = 0; a < 3; ++a) {
    const auto& force = log.Column(axes[a]);
    for (size_t k = 1; k < t.size(); ++k) {
      const double change = force[k] - force[k - 1];
      sums[a == 2] += change * change * dt / (t[k] - t[k - 1]);
      ++counts[a == 2];
    }
  }
  l[L::kForceProcessXy] = std::max(l[L::kForceProcessXy], std::sqrt(sums[0] / counts[0]));
  l[L::kForceProcessZ] = std::max(l[L::kForceProcessZ], std::sqrt(sums[1] / counts[1]));
  return l;
}

/// Vector RMS error of a force estimate (columns fx, fy, fz against the
/// log's truth) over the rows from `after` seconds on.
inline double ForceRmse(const FlightLog& estimate, double after = 1.0) {
  const auto& t = estimate.Column("t");
  const char* est[3] = {"fx", "fy", "fz"};
  const char* truth[3] = {"fx_true", "fy_true", "fz_true"};
  double sum = 0.0;
  int n = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    if (t[k] < after) continue;
    for (int a = 0; a < 3; ++a) {
      const double e = estimate.Column(est[a])[k] - estimate.Column(truth[a])[k];
      sum += e * e;
    }
    ++n;
  }
  return std::sqrt(sum / n);
}

/// The naive estimate: m times the 0.2 s backward difference of the logged
/// velocity, minus the mean thrust force over that window, plus m g; vector
/// RMS error against the truth from `after` on.
inline double FiniteDifferenceRmse(const FlightLog& log, double mass, double after = 1.0,
                                   double window = 0.2) {
  const auto& t = log.Column("t");
  const char* v[3] = {"vx", "vy", "vz"};
  const char* truth[3] = {"fx_true", "fy_true", "fz_true"};
  const auto& thrust = log.Column("thrust");
  const auto& roll = log.Column("roll");
  const auto& pitch = log.Column("pitch");
  const auto& yaw = log.Column("yaw");
  auto body_z = [&](size_t k) {
    const double cr = std::cos(roll[k]), sr = std::sin(roll[k]), cp = std::cos(pitch[k]),
                 sp = std::sin(pitch[k]), cy = std::cos(yaw[k]), sy = std::sin(yaw[k]);
    return Eigen::Vector3d(cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr);
  };
  double sum = 0.0;
  int n = 0;
  size_t first = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    while (t[k] - t[first] > window) ++first;
    if (t[k] < after || first == k) continue;
    Eigen::Vector3d mean_thrust = Eigen::Vector3d::Zero();
    for (size_t j = first; j < k; ++j) mean_thrust += thrust[j] * body_z(j) * (t[j + 1] - t[j]);
    mean_thrust /= t[k] - t[first];
    for (int a = 0; a < 3; ++a) {
      const double acceleration =
          (log.Column(v[a])[k] - log.Column(v[a])[first]) / (t[k] - t[first]);
      const double f = mass * acceleration - mean_thrust[a] + (a == 2 ? mass * kGravity : 0.0);
      const double e = f - log.Column(truth[a])[k];
      sum += e * e;
    }
    ++n;
  }
  return std::sqrt(sum / n);
}

}  // namespace proxima::testing

#endif  // PROXIMA_TEST_SUPPORT_ESTIMATION_FAMILY_H_

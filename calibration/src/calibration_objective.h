// The calibration's residuals, templated on the scalar so that one Jet pass
// gives the cost, its gradient and the Gauss-Newton information.
#ifndef PROXIMA_CALIBRATION_SRC_CALIBRATION_OBJECTIVE_H_
#define PROXIMA_CALIBRATION_SRC_CALIBRATION_OBJECTIVE_H_

#include <array>
#include <cmath>
#include <vector>

#include "proxima/calibration/calibration.h"
#include "proxima/models/integrators.h"
#include "proxima/models/proximity_effect.h"
#include "proxima/models/state_layout.h"
#include "proxima/models/thrust_model.h"
#include "proxima/models/translational_model.h"

namespace proxima::calibration_internal {

// One log's samples, in the model's layout: the commands (every usable
// row, each held until the next) and the measurements (the rows with a
// position and velocity fix: all of them, or on a multi-rate log, such as
// PX4's 10 Hz position beside 250 Hz attitude and throttle, the fixes).
struct Samples {
  // Per command row.
  std::vector<double> t;                        // when each row's command was issued
  std::vector<std::array<double, 3>> attitude;  // roll, pitch, yaw of the row
  // The command: throttle in [0, 1] through the thrust map, or (where the
  // fit does not involve the map and the log has no throttle) thrust [N].
  std::vector<double> throttle, voltage;  // NaN where unknown
  // Each rotor's plane to the ceiling (a quad-X at the sample's attitude),
  // NaN where unknown [m].
  std::vector<std::array<double, 4>> rotor_distances;
  // Per measurement.
  std::vector<double> measured_t;         // when its state was measured (t_capture)
  std::vector<std::array<double, 6>> pv;  // p, v
  std::vector<std::size_t> command;       // its row's command
  bool thrust_in_newtons = false;
  double payload = 0.0;
  double min_rotor_distance = 0.0;  // rotor plane to ceiling, closest used [m]
  // [first, last] measurement index of each segment.
  std::vector<std::pair<std::size_t, std::size_t>> segments;
};

// Throws LogFormatError naming the log and what it lacks. Without
// `needs_thrust_map`, a log with `thrust` but no `throttle` is read in newtons.
Samples PrepareSamples(const CalibrationLog& log, const CalibrationOptions& options,
                       bool needs_voltage, bool needs_ceiling, bool needs_thrust_map);

// The prediction-error objective's Kalman filter (per axis on [p_i, v_i,
// F_i, dF_i], the force a random walk plus an integrated one): at every
// sample after a run's first, the
// gain that corrects the axis' state by its innovation and the innovation's
// whitening, sequential (position, then velocity given position). The
// gains follow from the noise levels and the sample times alone, not from
// the fitted parameters, so they are computed once per set of levels.
struct AxisUpdate {
  double gain[4][2] = {};                  // rows p, v, F, dF; columns the two innovations
  double w00 = 0.0, w10 = 0.0, w11 = 0.0;  // n0 = w00 e0, n1 = w10 e0 + w11 e1
  double log_det = 0.0;                    // ln det of the innovation covariance
};
// Per log, per sample, per axis group (0: x and y, 1: z).
using FilterGains = std::vector<std::vector<std::array<AxisUpdate, 2>>>;

// Calls sink(residual, kind, segment) for every weighted residual of every
// log, for the parameters theta (CalibrationParameter order); kind 0 is a
// position, 1 a velocity residual; segments are numbered over all logs.
// With `filter` (the prediction-error objective) the state runs on across
// segments that share a sample, corrected at every sample, and residuals
// are the whitened innovations. Returns false if the model failed
// (non-finite state).
template <typename T, typename Sink>
bool ForEachResidual(const std::vector<Samples>& logs, const CalibrationOptions& options,
                     bool use_voltage, CeilingModel ceiling, const T* theta,
                     const FilterGains* filter, Sink&& sink) {
  const ExplicitRk4<TranslationalModel> integrator(TranslationalModel(),
                                                   IntegratorOptions::WithSteps(1));
  const T& mass = theta[static_cast<int>(CalibrationParameter::kMass)];
  const T& max_thrust = theta[static_cast<int>(CalibrationParameter::kMaxThrust)];
  const T& curve = theta[static_cast<int>(CalibrationParameter::kThrustCurve)];
  const T& drag_horizontal = theta[static_cast<int>(CalibrationParameter::kDragHorizontal)];
  const T& drag_vertical = theta[static_cast<int>(CalibrationParameter::kDragVertical)];
  const T& alpha = theta[static_cast<int>(CalibrationParameter::kCeilingAlpha)];
  const bool output_error = options.objective == CalibrationObjective::kOutputError;

  int segment = 0;
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const Samples& s = logs[l];
    const T p[parameter::kSize] = {mass + s.payload, drag_horizontal, drag_vertical};
    // The commanded thrust at sample k.
    auto command_at = [&](std::size_t k) {
      const T throttle(s.throttle[k]);
      T thrust = s.thrust_in_newtons ? throttle : max_thrust * NormalizedThrust(curve, throttle);
      if (use_voltage && !s.thrust_in_newtons) {
        const double ratio = s.voltage[k] / options.reference_voltage;
        thrust *= ratio * ratio;
      }
      if (ceiling != CeilingModel::kNone) {
        // Each rotor at its own distance, with the plant's clamps of d / R;
        // the rotors taken to share the thrust equally.
        T factor(0.0);
        for (double d : s.rotor_distances[k]) {
          factor +=
              CeilingFactor(ceiling, d / options.rotor_radius, alpha, ProximityEffectOptions());
        }
        thrust *= 0.25 * factor;
      }
      return thrust;
    };
    T x[state::kSize]{}, next[state::kSize]{}, u[input::kSize]{};
    T rate[3]{};  // the filter's force rates [N/s]
    std::size_t j = 0;
    T motor(0.0);
    for (std::size_t n = 0; n < s.segments.size(); ++n, ++segment) {
      const auto [first, last] = s.segments[n];
      const bool continues = filter && n > 0 && s.segments[n - 1].second == first;
      if (!continues) {
        for (int i = 0; i < 6; ++i) x[i] = T(s.pv[first][i]);
        for (int i = 6; i < state::kSize; ++i) x[i] = T(0.0);
        for (T& r : rate) r = T(0.0);
        // The command in force when the first state was measured (it may
        // have been measured before its row's command was issued).
        j = s.command[first];
        while (j > 0 && s.t[j] > s.measured_t[first]) --j;
        // The rotors' state (sqrt of thrust) at the first measurement: run
        // the motor model over the commands of the 5 time constants before it.
        using std::sqrt;
        std::size_t w = j;
        while (w > 0 && s.t[j] - s.t[w - 1] < 5.0 * options.motor_time_constant) --w;
        motor = sqrt(command_at(w));
        for (; w < j; ++w) {
          const double decay = std::exp(-(s.t[w + 1] - s.t[w]) / options.motor_time_constant);
          const T target = sqrt(command_at(w));
          motor = target + (motor - target) * decay;
        }
        if (j < s.t.size() && s.t[j] < s.measured_t[first] && options.motor_time_constant > 0.0) {
          const double decay =
              std::exp(-(s.measured_t[first] - s.t[j]) / options.motor_time_constant);
          const T target = sqrt(command_at(j));
          motor = target + (motor - target) * decay;
        }
      }
      for (std::size_t k = first; k < last; ++k) {
        if (!output_error && !filter) {
          for (int i = 0; i < 6; ++i) x[i] = T(s.pv[k][i]);
        }
        // From one measurement to the next, in pieces split where a new
        // command was issued.
        double from = s.measured_t[k];
        const double to = s.measured_t[k + 1];
        while (from < to - 1e-12) {
          while (j + 1 < s.t.size() && s.t[j + 1] <= from + 1e-12) ++j;
          const double until = j + 1 < s.t.size() ? std::min(to, s.t[j + 1]) : to;
          const double dt = until - from;
          // Rotor speeds answer a held command at first order and thrust
          // goes with speed squared (as the plant's motors): with w the
          // square root of thrust, the exact mean of w^2 over the piece
          // drives the step and the end value of w carries on.
          const T command = command_at(j);
          for (int i = 0; i < 3; ++i) u[input::kRoll + i] = T(s.attitude[j][i]);
          if (options.motor_time_constant > 0.0) {
            using std::sqrt;
            const double tau = options.motor_time_constant;
            const double decay = std::exp(-dt / tau);
            const double w1 = tau / dt * (1.0 - decay);
            const double w2 = tau / (2.0 * dt) * (1.0 - decay * decay);
            const T target = sqrt(command);
            const T offset = motor - target;
            u[input::kThrust] = target * target + 2.0 * w1 * target * offset + w2 * offset * offset;
            motor = target + offset * decay;
          } else {
            u[input::kThrust] = command;
          }
          if (!integrator.Step(x, u, p, dt, next)) return false;
          for (int i = 0; i < state::kSize; ++i) x[i] = next[i];
          // The force's ramp over the piece, by superposition (the model is
          // linear in the force; drag on this small part is neglected).
          for (int i = 0; filter && i < 3; ++i) {
            x[state::kPosition + i] += rate[i] * (dt * dt * dt / 6.0) / p[parameter::kMass];
            x[state::kVelocity + i] += rate[i] * (dt * dt / 2.0) / p[parameter::kMass];
            x[state::kForce + i] += rate[i] * dt;
          }
          from = until;
        }
        if (filter) {
          for (int i = 0; i < 3; ++i) {
            const AxisUpdate& a = (*filter)[l][k + 1][i == 2];
            const T e0 = s.pv[k + 1][i] - x[state::kPosition + i];
            const T e1 = s.pv[k + 1][3 + i] - x[state::kVelocity + i];
            sink(a.w00 * e0, 0, segment);
            sink(a.w10 * e0 + a.w11 * e1, 1, segment);
            const int rows[3] = {state::kPosition + i, state::kVelocity + i, state::kForce + i};
            for (int r = 0; r < 3; ++r) x[rows[r]] += a.gain[r][0] * e0 + a.gain[r][1] * e1;
            rate[i] += a.gain[3][0] * e0 + a.gain[3][1] * e1;
          }
          continue;
        }
        if (output_error) {
          for (int i = 0; i < 3; ++i) {
            sink((x[i] - s.pv[k + 1][i]) / options.position_sigma, 0, segment);
          }
        }
        for (int i = 3; i < 6; ++i) {
          sink((x[i] - s.pv[k + 1][i]) / options.velocity_sigma, 1, segment);
        }
      }
    }
  }
  return true;
}

}  // namespace proxima::calibration_internal

#endif  // PROXIMA_CALIBRATION_SRC_CALIBRATION_OBJECTIVE_H_

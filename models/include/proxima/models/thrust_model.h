#ifndef PROXIMA_MODELS_THRUST_MODEL_H_
#define PROXIMA_MODELS_THRUST_MODEL_H_

#include <string>

namespace proxima {

/// PX4's throttle-to-thrust map (THR_MDL_FAC form, docs/design.md):
///   F = T_max [(1 - f) u + f u^2] (V / V_ref)^2,
/// with u the normalised collective throttle in [0, 1]. The voltage factor
/// applies only when reference_voltage > 0 and a voltage is known.
/// The throttle map's shape, thrust over T_max at the reference voltage:
/// (1 - f) u + f u^2 for the curve f and throttle u (either may be a Jet).
template <typename C, typename U>
auto NormalizedThrust(const C& curve, const U& throttle) {
  return (1.0 - curve) * throttle + curve * throttle * throttle;
}

struct ThrustModel {
  double max_thrust = 0.0;         ///< T_max, collective at full throttle [N]
  double curve = 0.38;             ///< f, PX4's THR_MDL_FAC [-]
  double reference_voltage = 0.0;  ///< V_ref [V]; 0 switches compensation off

  /// True once max_thrust is set.
  bool IsSet() const { return max_thrust > 0.0; }
  bool IsValid(std::string* error) const;
  /// Collective thrust [N] for a throttle and (optionally) a battery voltage.
  template <typename T>
  T Thrust(const T& throttle, const T& voltage) const {
    T thrust = T(max_thrust) * NormalizedThrust(curve, throttle);
    if (reference_voltage > 0.0 && voltage > T(0.0)) {
      const T ratio = voltage / T(reference_voltage);
      thrust *= ratio * ratio;
    }
    return thrust;
  }
  /// The throttle that gives `thrust` [N] (the inverse of Thrust()), not
  /// clamped to [0, 1]; voltage <= 0 means unknown.
  double Throttle(double thrust, double voltage) const;
};

}  // namespace proxima

#endif  // PROXIMA_MODELS_THRUST_MODEL_H_

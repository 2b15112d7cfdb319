#ifndef PROXIMA_MODELS_ROTOR_DRAG_H_
#define PROXIMA_MODELS_ROTOR_DRAG_H_

#include <string>
#include <type_traits>

namespace proxima {

/// A linear drag in the body frame, F_b = -diag(k_h, k_h, k_v) v_b: the
/// rotor drag of a multirotor (the blades' flapping and induced drag grow
/// with the airspeed along the rotor plane, k_h, and less across it, k_v).
/// In the world frame F = -(k_h v + (k_v - k_h) (b_z . v) b_z), b_z the
/// body z axis; equal coefficients are an isotropic drag -k v.
struct RotorDrag {
  double horizontal = 0.0;  ///< k_h, along body x and y [N s/m]
  double vertical = 0.0;    ///< k_v, along body z [N s/m]

  /// The same coefficient on every axis.
  static RotorDrag Isotropic(double coefficient) { return {coefficient, coefficient}; }
  bool IsZero() const { return horizontal == 0.0 && vertical == 0.0; }
  /// False (with the rule broken in `error`) unless both are finite and >= 0.
  bool IsValid(std::string* error) const;
};

/// Whether a scalar (double, or a ceres::Jet: its value and every
/// derivative) is exactly zero.
template <typename T>
bool IsExactlyZero(const T& x) {
  if constexpr (std::is_floating_point_v<T>) {
    return x == 0.0;
  } else {
    return x.a == 0.0 && (x.v.array() == 0.0).all();
  }
}

/// The world-frame drag force of a body whose z axis is `body_z` (unit) at
/// world velocity `v`, with the coefficients k_h, k_v: into `force`.
/// Templated on the scalar for the models' exact Jacobians.
template <typename T>
void RotorDragForce(const T* body_z, const T* v, const T& horizontal, const T& vertical, T* force) {
  // Without drag (value and derivatives zero: the models' default) the
  // force is zero: skipped, as most evaluations with Jets would pay for it.
  if (IsExactlyZero(horizontal) && IsExactlyZero(vertical)) {
    for (int i = 0; i < 3; ++i) force[i] = T(0.0);
    return;
  }
  const T along =
      (vertical - horizontal) * (body_z[0] * v[0] + body_z[1] * v[1] + body_z[2] * v[2]);
  for (int i = 0; i < 3; ++i) force[i] = -(horizontal * v[i] + along * body_z[i]);
}

}  // namespace proxima

#endif  // PROXIMA_MODELS_ROTOR_DRAG_H_

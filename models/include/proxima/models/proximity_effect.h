#ifndef PROXIMA_MODELS_PROXIMITY_EFFECT_H_
#define PROXIMA_MODELS_PROXIMITY_EFFECT_H_

#include <cmath>
#include <string>
#include <vector>

namespace proxima {

/// How a rotor's thrust grows near a ceiling, at fixed rotor speed.
enum class CeilingModel {
  kNone,
  /// k_c(s) = 1/2 + 1/2 sqrt(1 + alpha / (8 s^2)), s = d / R (momentum theory,
  /// as in public Crazyflie and JSK aerial-robot code).
  kMomentumTheory,
  /// k_c(s) = 1 / (1 - (1 / (4 s))^2): the inverted Cheeseman-Bennett form,
  /// a stronger stress model with a pole at d = R / 4.
  kInvertedCheesemanBennett,
};

/// Parses "none", "momentum" or "stress"; throws std::invalid_argument.
CeilingModel ParseCeilingModel(const std::string& name);
/// The name ParseCeilingModel() accepts for a model, and all of them.
std::string CeilingModelName(CeilingModel model);
std::vector<std::string> CeilingModelNames();

/// Ceiling and ground effect on each rotor's thrust (docs/design.md, "Physics of the simulator").
struct ProximityEffectOptions {
  CeilingModel ceiling_model = CeilingModel::kMomentumTheory;
  double alpha = 1.0;  ///< momentum-theory coefficient [-] (0.43..1.6 seen)
  /// Momentum model: s = d / R is clamped to at least this [-].
  double min_ceiling_ratio = 0.2;
  /// Stress model: s is clamped to at least this, away from its pole [-].
  double min_stress_ratio = 0.3;
  bool ground_effect = true;
  /// Ground effect: z / R is clamped to at least this [-].
  double min_ground_ratio = 0.5;

  bool IsValid(std::string* error) const;
};

/// The momentum-theory factor k_c(s) = 1/2 + 1/2 sqrt(1 + alpha / (8 s^2))
/// at s = d / R (already clamped); templated on both so that calibration
/// can fit alpha and the controller differentiate through the distance.
template <typename S, typename T>
auto MomentumCeilingFactor(const S& s, const T& alpha) -> decltype(S() + T()) {
  using R = decltype(S() + T());
  using std::sqrt;
  return R(0.5) + R(0.5) * sqrt(R(1.0) + alpha / (8.0 * s * s));
}

/// k_c(s) of `model` at s = d / R, clamped as `options` say, with the
/// momentum model's alpha given apart (templated as MomentumCeilingFactor).
template <typename S, typename T>
auto CeilingFactor(CeilingModel model, const S& s, const T& alpha,
                   const ProximityEffectOptions& options) -> decltype(S() + T()) {
  using R = decltype(S() + T());
  switch (model) {
    case CeilingModel::kNone:
      return R(1.0);
    case CeilingModel::kMomentumTheory:
      return MomentumCeilingFactor(s > options.min_ceiling_ratio ? s : S(options.min_ceiling_ratio),
                                   alpha);
    case CeilingModel::kInvertedCheesemanBennett: {
      const S c = s > options.min_stress_ratio ? s : S(options.min_stress_ratio);
      const S q = 1.0 / (4.0 * c);
      return R(1.0) / (R(1.0) - q * q);
    }
  }
  return R(1.0);
}

/// Thrust factor k_c >= 1 of a rotor whose plane is `distance` [m] below the
/// ceiling; 1 for CeilingModel::kNone.
double CeilingThrustFactor(double distance, double rotor_radius,
                           const ProximityEffectOptions& options);
/// Cheeseman-Bennett factor 1 / (1 - (R / (4 z))^2) of a rotor whose plane is
/// `height` [m] above the ground; 1 when ground effect is off.
double GroundThrustFactor(double height, double rotor_radius,
                          const ProximityEffectOptions& options);

}  // namespace proxima

#endif  // PROXIMA_MODELS_PROXIMITY_EFFECT_H_

#ifndef PROXIMA_CONTROL_CEILING_PREDICTION_H_
#define PROXIMA_CONTROL_CEILING_PREDICTION_H_

#include <Eigen/Core>

#include "proxima/control/force_parameterized_model.h"
#include "proxima/models/ceiling_thrust_gain.h"
#include "proxima/models/integrators.h"

namespace proxima {

/// The NMPC's interval under a known ceiling: ForceParameterizedModel with
/// the thrust it delivers, the commanded (free-air) thrust times
/// CeilingThrustGain at the interval's starting height and commanded tilt,
/// held over the interval as the input is. So the ceiling's pull follows
/// each node's predicted height; within one interval (10 ms, under a
/// millimetre of travel near a ceiling) the gain's change is left out,
/// which keeps the model linear in the state and its sensitivities as
/// cheap as without a ceiling (ProximityAwareModel through GL4's Newton
/// iterations costs four times as much: docs/controller.md).
class CeilingIntervalDynamics {
 public:
  using Dynamics = DiscreteDynamics<ForceParameterizedModel>;
  using Jacobians = Dynamics::Jacobians;

  /// The free-air discretisation (copied: it is a few options).
  CeilingIntervalDynamics(const Dynamics& dynamics, const CeilingKnowledge& ceiling)
      : dynamics_(dynamics), ceiling_(ceiling) {}

  /// u with its thrust scaled by the ceiling's gain at x's height and u's tilt.
  Eigen::Vector4d DeliveredInput(const double* x, const double* u) const;

  /// x_next after dt seconds (false if the model fails).
  bool Step(const double* x, const double* u, const double* p, double dt, double* x_next) const;

  /// x_next and its Jacobians with respect to x and u: the free-air
  /// interval's at the delivered input, chained through the gain's
  /// derivatives in the height, the roll and the pitch (exact). `cache` as
  /// the free-air LinearizeStateInput's.
  bool LinearizeStateInput(const double* x, const double* u, const double* p, double dt,
                           double* x_next, Jacobians* jacobians,
                           Dynamics::IntervalCache* cache = nullptr) const;

  const CeilingKnowledge& ceiling() const { return ceiling_; }

 private:
  Dynamics dynamics_;
  CeilingKnowledge ceiling_;
};

}  // namespace proxima

#endif  // PROXIMA_CONTROL_CEILING_PREDICTION_H_

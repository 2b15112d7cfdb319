#ifndef PROXIMA_MODELS_INTEGRATOR_OPTIONS_H_
#define PROXIMA_MODELS_INTEGRATOR_OPTIONS_H_

// The integrators' options and kinds, apart from the integrators themselves
// (integrators.h), so that options structs can name them without the
// automatic differentiation behind the integrators.

#include <string>

namespace proxima {

/// Options shared by the integrators.
struct IntegratorOptions {
  /// Integration steps per call (per shooting interval); paper: 2.
  int steps_per_interval = 2;
  /// Newton iterations allowed on the implicit stage equations (GL4 only).
  int max_newton_iterations = 10;
  /// Newton stops when the stage residual max |K - f(x + h A K)| is at most
  /// tolerance * (1 + max |K|) (GL4 only).
  double newton_tolerance = 1e-12;

  bool IsValid(std::string* error) const;
  /// Default options with `steps` integration steps per interval.
  static IntegratorOptions WithSteps(int steps) {
    IntegratorOptions o;
    o.steps_per_interval = steps;
    return o;
  }
};

/// Which integrator discretises a model.
enum class IntegratorKind { kGaussLegendre4, kRk4 };

/// Parses "gl4" or "rk4"; throws std::invalid_argument naming both.
IntegratorKind ParseIntegratorKind(const std::string& name);
/// The name ParseIntegratorKind reads.
std::string IntegratorKindName(IntegratorKind kind);

}  // namespace proxima

#endif  // PROXIMA_MODELS_INTEGRATOR_OPTIONS_H_
